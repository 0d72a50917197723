// The one exception for bad input (scene files, --set overrides, data files).
// The CLI prints what() and exits with status 2, so the message alone must
// tell the user where the problem is and what would be accepted.
#pragma once

#include <stdexcept>
#include <string>

namespace granseg {

struct InputError : std::runtime_error {
  std::string file;  // the file read, or "--set" for a command-line override
  std::string key;   // the offending dotted key; empty when none applies

  InputError(std::string file_, std::string key_, std::string message)
      : std::runtime_error(key_.empty() ? file_ + ": " + message
                                        : file_ + ": key '" + key_ + "': " + message),
        file(std::move(file_)),
        key(std::move(key_)) {}
};

}  // namespace granseg

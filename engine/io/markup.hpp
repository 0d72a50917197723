// Escaping text for XML and HTML (ParaView files, the validation report).
#pragma once

#include <string>
#include <string_view>

namespace granseg {

inline std::string markup_escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace granseg

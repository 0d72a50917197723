// Every results file is written through path.tmp and renamed over path, so a
// reader (ParaView, a resumed run, a sweep) never sees half a file; a write
// that fails or throws removes path.tmp and leaves path as it was.
#pragma once

#include <cstdio>
#include <functional>
#include <string>

namespace granseg {

void write_atomically(const std::string& path, const std::function<void(std::FILE*)>& write);

}  // namespace granseg

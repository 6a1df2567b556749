#include "runtime/data_path.h"

#include <filesystem>
#include <system_error>

namespace shearer {

std::string dataFile(const std::string& relative) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "shearer-sim" / relative;
    if (exe.parent_path().filename() == "bin" && fs::exists(installed, ec))
      return installed.string();
  }
  return (fs::path(SHEARER_SOURCE_DIR) / relative).string();
}

}  // namespace shearer

#include "tools/demo/data_path.hpp"

#include <system_error>

namespace ambidex::demo {
namespace {

std::filesystem::path DataFolder() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "ambidex";
    if (std::filesystem::exists(installed / "scenes" / "grasp_demo.yaml", ec)) return installed;
  }
  return AMBIDEX_SOURCE_DIR;
}

}  // namespace

std::filesystem::path DataPath(std::string_view relative) {
  static const std::filesystem::path folder = DataFolder();
  return folder / relative;
}

}  // namespace ambidex::demo

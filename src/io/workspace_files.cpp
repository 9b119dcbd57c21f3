#include "dmg/io/workspace_files.hpp"

#include "core/detail/output_file.hpp"
#include "dmg/io/field_image.hpp"
#include "dmg/io/npy.hpp"

namespace dmg {
namespace {

std::string withSuffix(const std::string& path, const std::string& suffix) {
  const auto slash = path.find_last_of('/'), dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash) || dot == slash + 1)
    return path + suffix;
  return path.substr(0, dot) + suffix + path.substr(dot);
}

}  // namespace

WorkspaceFiles WorkspaceFiles::named(const std::string& npy, const std::string& png,
                                     bool reachable) {
  return {npy, reachable ? withSuffix(npy, "-reachable") : "", png,
          png.empty() ? "" : withSuffix(png, "-log")};
}

ArmWorkspace writeWorkspace(const WorkspaceFiles& files,
                            const std::function<ArmWorkspace()>& compute) {
  // Every path claimed by the output rule before the work (core/detail/output_file.hpp).
  detail::OutputFiles out;
  using detail::OutputKind;
  auto reserve = [&out](const std::string& path, OutputKind kind) {  // messages begin with the path
    return path.empty() ? std::string() : out.reserve(path, kind, "");
  };
  const std::string density = reserve(files.density, OutputKind::Npy);
  const std::string reachable = reserve(files.reachable, OutputKind::Npy);
  const std::string png = reserve(files.png, OutputKind::Png),
                    logPng = reserve(files.logPng, OutputKind::Png);
  ArmWorkspace w = compute();
  writeFieldNpy(density, w.density);
  if (!reachable.empty()) writeFieldNpy(reachable, w.reach);
  if (!png.empty()) writePng(png, slicesWithContour(w.density, w.reach, GreyScale::Linear));
  if (!logPng.empty()) writePng(logPng, slicesWithContour(w.density, w.reach, GreyScale::Log));
  out.commit();
  return w;
}

}  // namespace dmg

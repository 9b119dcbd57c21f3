// A workspace's files (include/dmg/io/workspace_files.hpp): their names, and all or nothing:
// an unwritable one fails before the work, a failing computation leaves no file behind.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "dmg/io/npy.hpp"
#include "dmg/io/workspace_files.hpp"

namespace dmg {
namespace {

namespace fs = std::filesystem;

TEST(WorkspaceFiles, NamesGoBeforeTheExtension) {
  const WorkspaceFiles f = WorkspaceFiles::named("out/W.npy", "out/W.png", true);
  EXPECT_EQ(f.reachable, "out/W-reachable.npy");
  EXPECT_EQ(f.logPng, "out/W-log.png");
  EXPECT_EQ(WorkspaceFiles::named("a.d/W", "", true).reachable,
            "a.d/W-reachable");  // a dot in a folder
  EXPECT_EQ(WorkspaceFiles::named("d/.npy", "", true).reachable, "d/.npy-reachable");
  const WorkspaceFiles plain = WorkspaceFiles::named("W.npy", "", false);
  EXPECT_EQ(plain.reachable, "");
  EXPECT_EQ(plain.png, "");
  EXPECT_EQ(plain.logPng, "");
}

TEST(WorkspaceFiles, AllOrNothing) {
  const std::string dir = ::testing::TempDir() + "dmg_workspace_files/";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const WorkspaceFiles files = WorkspaceFiles::named(dir + "W.npy", dir + "W.png", true);
  Arm arm;
  arm.segments = {ArmSegment::binaryVgt(2, 0.12, 0.2, 0.2)};
  ArmDensityOptions o;
  o.progress = false;
  const GridSpec g = reachGrid(arm, 0.02, 4);
  bool ran = false;
  EXPECT_THROW(writeWorkspace(WorkspaceFiles::named(dir + "missing/W.npy", "", false),
                              [&] {
                                ran = true;
                                return armWorkspace(arm, g, WorkspaceMethod::Brute);
                              }),
               std::runtime_error);
  EXPECT_FALSE(ran);  // refused before the work
  EXPECT_THROW(writeWorkspace(files, []() -> ArmWorkspace { throw std::invalid_argument("no"); }),
               std::invalid_argument);
  EXPECT_TRUE(fs::is_empty(dir));  // not even a temporary
  const ArmWorkspace w =
      writeWorkspace(files, [&] { return armWorkspace(arm, g, WorkspaceMethod::Brute, false, o); });
  for (const std::string& f : {files.density, files.reachable, files.png, files.logPng})
    EXPECT_TRUE(fs::exists(f)) << f;
  EXPECT_EQ(readFieldNpy<float>(files.reachable, g.cell).values(), w.reach.values());
}

}  // namespace
}  // namespace dmg

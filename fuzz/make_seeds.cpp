// Writes the binary seed files of the fuzz corpora with the library's own writers, so they
// always match the current formats (a committed binary seed would go stale with a format
// version), and the generated hostile seeds (collada_seeds.hpp, image_seeds.hpp: too big or
// too many to commit): make_seeds OUT_DIR creates OUT_DIR/{npy,dmgc,dmgt,map_image,collada,
// ros_map,output_rule}/.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "arm/detail/tail_cache.hpp"
#include "collada_seeds.hpp"
#include "dmg/arm/arm.hpp"
#include "dmg/cspace/cspace.hpp"
#include "dmg/io/arm_file.hpp"
#include "dmg/io/npy.hpp"
#include "dmg/io/world.hpp"
#include "fixtures.hpp"
#include "image_seeds.hpp"

namespace {

std::string folder(const std::string& out, const std::string& name) {
  const std::string dir = out + "/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

void npySeeds(const std::string& dir) {
  const std::vector<float> f = {0.f, 1.f, 2.5f, -3.f, 0.25f, 7.f, 1e-3f, 4.f};
  const std::vector<double> d = {0.5, -1.0, 2.0, 3.0, 1e-9, 6.0};
  dmg::writeNpy<float>(dir + "/f4-2x2x2.npy", {2, 2, 2}, f.data());
  dmg::writeNpy<double>(dir + "/f8-2x3.npy", {2, 3}, d.data());
  dmg::writeNpy<float>(dir + "/f4-8.npy", {8}, f.data());
}

void gridSeeds(const std::string& dir) {
  dmg::World world;
  dmg::Polygon block;
  block.outer = {{0.8, 0.8}, {1.2, 0.8}, {1.2, 1.2}, {0.8, 1.2}};
  world.obstacles = {block};
  world.extent = {0, 0, 2, 2};
  dmg::Robot robot;
  dmg::Polygon body;
  body.outer = {{-0.2, -0.1}, {0.2, -0.1}, {0.2, 0.1}, {-0.2, 0.1}};
  robot.shape = {body};
  dmg::CspaceOptions o;
  o.cell = 0.25;
  o.orientations = 4;
  o.threads = 1;
  o.progress = false;
  // One grid with the overlap values and one with the classes only: both section layouts.
  dmg::saveOverlapGrid(dir + "/small-overlap.dmgc",
                       dmg::buildOverlapGrid(world, robot, world.extent, o));
  o.storeOverlap = false;
  dmg::saveOverlapGrid(dir + "/small-classes.dmgc",
                       dmg::buildOverlapGrid(world, robot, world.extent, o));
}

void tailSeeds(const std::string& dir) {
  const dmg::Arm arm = dmg::parseArm("type: revolute\nstops: 4\nlinks: [0.5, 0.5]\n", "seed");
  const std::vector<dmg::GridSpec> grids = {dmg::GridSpec::centered(4, 4, 2, 0.5),
                                            dmg::GridSpec::centered(2, 3, 1, 0.25)};
  std::vector<dmg::Field<float>> tails;
  for (const dmg::GridSpec& g : grids) {
    dmg::Field<float> f(g, 0.f);
    for (std::size_t i = 0; i < f.size(); ++i) f.data()[i] = static_cast<float>(i) * 0.5f;
    tails.push_back(std::move(f));
  }
  const std::uint64_t digest = dmg::detail::tailCacheDigest(arm, grids, 1);
  dmg::detail::saveTailCache(dir + "/two-tails.dmgt", digest, tails);
  dmg::detail::saveTailCache(dir + "/no-tails.dmgt", digest, {});
}

void imageSeeds(const std::string& dir) {
  dmg::fuzz::writePngFixture(dir + "/rgb.png");
  std::ofstream(dir + "/grey.pgm", std::ios::binary) << dmg::fuzz::pgmFixture();
  std::ofstream(dir + "/plain.ppm", std::ios::binary) << dmg::fuzz::ppmFixture();
  for (const auto& [name, bytes] : dmg::fuzz::cheapImageSeeds()) {
    if (bytes.size() > 8192)
      throw std::runtime_error("image seed " + name + " exceeds fuzz_map_image's -max_len");
    std::ofstream(dir + "/" + name, std::ios::binary) << bytes;
  }
}

/// ROS map YAMLs that name the big images fuzz_ros_map writes beside them (fixtures.hpp), in
/// each mode. Few on purpose: each one decodes millions of pixels per execution; the 2^28-pixel
/// ones only with DMG_FUZZ_BIG_MAPS=1 (image_seeds.hpp says why).
void rosMapSeeds(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> seeds = {
      {"checker-limit.png", "trinary"}, {"checker-over.png", "trinary"},
      {"checker-2k.png", "scale"},      {"stripes-2k.png", "trinary"},
      {"hstripes-2k.png", "raw"},       {"flat-2k.png", "trinary"},
      {"wide-checker.png", "scale"},    {"huge-claim.pgm", "trinary"},
      {"huge-claim-plain.pgm", "raw"},  {"over-limit.pgm", "trinary"},
  };
  if (const char* big = std::getenv("DMG_FUZZ_BIG_MAPS"); big && std::string(big) == "1")
    seeds.insert(seeds.end(), {{"checker-16k.png", "trinary"}, {"flat-16k.png", "scale"}});
  for (const auto& [image, mode] : seeds)
    std::ofstream(dir + "/" + image + "-" + mode + ".yaml")
        << "image: " << image << "\nmode: " << mode
        << "\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: "
           "0.65\nfree_thresh: 0.196\n";
}

/// Scripts for fuzz_output_rule (its steps are 4 bytes: setup, mode/kind/force/relative,
/// length, fill): one file per setup, each trying the 7 modes with rotating kinds, modes 4-6
/// forced, the odd setups by relative paths. The harness reads every byte modulo its counts,
/// so any bytes are valid; these only put every setup and mode in the first corpus. No seed
/// breaks a promise (mode 6 unforced does, today: fuzz/findings/), or libFuzzer would stop
/// at loading them and never fuzz.
void outputRuleSeeds(const std::string& dir) {
  for (int setup = 0; setup < 19; ++setup) {
    std::string script;
    for (int mode = 0; mode < 7; ++mode) {
      const int kind = (setup + mode) % 5, force = mode >= 4 ? 1 : 0;
      script += static_cast<char>(setup);
      script += static_cast<char>(mode + 7 * kind + 35 * force +
                                  70 * (setup % 2));  // odd setups: relative paths
      script += static_cast<char>(16 + 8 * mode);
      script += static_cast<char>('A' + setup);
    }
    std::ofstream(dir + "/setup-" + std::to_string(setup) + ".bin", std::ios::binary) << script;
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds OUT_DIR\n");
    return 2;
  }
  try {
    const std::string out = argv[1];
    npySeeds(folder(out, "npy"));
    gridSeeds(folder(out, "dmgc"));
    tailSeeds(folder(out, "dmgt"));
    imageSeeds(folder(out, "map_image"));
    dmg::fuzz::writeColladaSeeds(folder(out, "collada"));
    rosMapSeeds(folder(out, "ros_map"));
    outputRuleSeeds(folder(out, "output_rule"));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}

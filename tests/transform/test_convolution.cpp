// The convolution by a method named at run time (include/dmg/transform/convolution.hpp) is the
// method it names, bit for bit (the same calls), and says what the DMG transform used.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "dmg/transform/convolution.hpp"
#include "dmg/transform/direct.hpp"

namespace dmg {
namespace {

Field<float> randomField(const GridSpec& g, unsigned seed) {
  Field<float> f(g);
  std::mt19937 rng(seed);
  for (std::size_t i = 0; i < f.size(); ++i)
    f.data()[i] = std::uniform_real_distribution<float>(0, 1)(rng);
  return f;
}

TEST(Convolution, IsTheNamedMethod) {
  const GridSpec g = GridSpec::centered(12, 12, 4, 0.1);
  const Field<float> a = randomField(g, 1), b = randomField(g, 2);
  FourierOptions o;
  o.padding = 2;
  ConvolutionInfo info;
  EXPECT_EQ(convolve(a, b, ConvolutionMethod::Direct, o, &info).values(),
            convolveDirect(a, b).values());
  EXPECT_EQ(info.nphi, 0);
  EXPECT_EQ(convolve(a, b, ConvolutionMethod::Rotate, o).values(),
            convolveRotate(a, b, 2.0).values());
  const DmgFourier<float> transform(g, o);
  EXPECT_EQ(convolve(a, b, ConvolutionMethod::Dmg, o, &info).values(),
            transform.convolve(a, b).values());
  EXPECT_EQ(info.nphi, transform.nphi());
  EXPECT_EQ(info.radii, transform.radii());
  EXPECT_EQ(info.paddedNx, transform.paddedNx());
  EXPECT_EQ(info.paddedNy, transform.paddedNy());
  EXPECT_EQ(info.products, transform.products());
  EXPECT_EQ(info.method, ConvolutionMethod::Dmg);
  // Auto runs what chooseConvolutionMethod names, and says which.
  const Field<float> viaAuto = convolve(a, b, ConvolutionMethod::Auto, o, &info);
  EXPECT_EQ(info.method, dmg::chooseConvolutionMethod(g));
  EXPECT_EQ(viaAuto.values(), convolve(a, b, info.method, o).values());
}

// The size rule's two sides, at its threshold nx·ny·N² = 64²·10².
TEST(Convolution, AutoChoosesRotateOnSmallGridsAndDmgOnLarge) {
  EXPECT_EQ(dmg::chooseConvolutionMethod(GridSpec::centered(64, 64, 10, 0.1)),
            ConvolutionMethod::Rotate);
  EXPECT_EQ(dmg::chooseConvolutionMethod(GridSpec::centered(65, 64, 10, 0.1)),
            ConvolutionMethod::Dmg);
  EXPECT_EQ(dmg::chooseConvolutionMethod(GridSpec::centered(128, 128, 10, 0.1)),
            ConvolutionMethod::Dmg);
  EXPECT_EQ(dmg::chooseConvolutionMethod(GridSpec::centered(256, 256, 4, 0.1)),
            ConvolutionMethod::Dmg);
  EXPECT_EQ(dmg::chooseConvolutionMethod(GridSpec::centered(16, 16, 4, 0.1)),
            ConvolutionMethod::Rotate);
}

TEST(Convolution, MethodNames) {
  EXPECT_EQ(parseConvolutionMethod("auto"), ConvolutionMethod::Auto);
  EXPECT_EQ(parseConvolutionMethod("dmg"), ConvolutionMethod::Dmg);
  EXPECT_EQ(parseConvolutionMethod("rotate"), ConvolutionMethod::Rotate);
  EXPECT_EQ(parseConvolutionMethod("direct"), ConvolutionMethod::Direct);
  EXPECT_THROW(parseConvolutionMethod("fft"), std::invalid_argument);
}

}  // namespace
}  // namespace dmg

// The .wprior asset: bit-exact round trip, and rejection of corrupt files.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "wavanim/base/error.h"
#include "wavanim/bake/codec/wavelet_clip_writer.h"
#include "wavanim/pose_prior/prior_asset.h"
#include "wavanim/runtime/crc32.h"

namespace wavanim {
namespace {

PriorAsset SmallAsset(bool with_gaussian = true) {
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  const int r = 6, K = 3, q = 2;
  std::vector<MfaComponent> components;
  for (int k = 0; k < K; ++k) {
    MfaComponent c;
    c.weight = 1.0 + k;
    c.mean = Eigen::VectorXd::NullaryExpr(r, [&] { return g(rng); });
    c.factors = Eigen::MatrixXd::NullaryExpr(r, q, [&] { return g(rng); });
    c.psi = Eigen::VectorXd::Constant(r, 0.1 + k);
    components.push_back(c);
  }
  std::vector<PoseDof> dofs;
  for (int i = 0; i < r; ++i) {
    PoseDof d;
    d.joint = "joint" + std::to_string(i / 3);
    d.type = static_cast<ChannelType>(static_cast<int>(ChannelType::kEulerX) + i % 3);
    d.has_limits = true;
    d.lower = -1.0 - i;
    d.upper = 1.0 + i;
    dofs.push_back(d);
  }
  PriorAsset asset;
  asset.layout = PoseLayout::FromDofs(dofs);
  asset.mfa = MfaModel(components);
  if (with_gaussian) {
    Eigen::MatrixXd cov = Eigen::MatrixXd::Identity(r, r) * 2.0;
    cov(0, 1) = cov(1, 0) = 0.5;
    asset.gaussian = GaussianPrior(Eigen::VectorXd::Zero(r), cov);
  }
  asset.training_poses = 1234;
  return asset;
}

void RefreshChecksum(std::string& bytes) {
  const std::uint32_t crc = Crc32(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &crc, 4);
}

TEST(Crc32, CheckValue) { EXPECT_EQ(Crc32("123456789", 9), 0xCBF43926u); }

// The sliced implementation against the definition (bit by bit), for every
// length up to 100 at every offset up to 7, and chained in pieces.
TEST(Crc32, AgreesWithTheBitwiseDefinition) {
  auto bitwise = [](const unsigned char* p, std::size_t n) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (std::size_t i = 0; i < n; ++i) {
      c ^= p[i];
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
  };
  std::vector<unsigned char> data(120);
  std::uint32_t x = 12345;
  for (unsigned char& b : data) b = static_cast<unsigned char>((x = x * 1103515245u + 12345u) >> 24);
  for (std::size_t offset = 0; offset < 8; ++offset)
    for (std::size_t n = 0; n + offset <= 108; ++n) ASSERT_EQ(Crc32(data.data() + offset, n), bitwise(data.data() + offset, n)) << offset << " " << n;
  EXPECT_EQ(Crc32(data.data() + 37, 83, Crc32(data.data(), 37)), bitwise(data.data(), 120));
}

TEST(PriorAsset, RoundTripIsBitExact) {
  for (const bool gaussian : {true, false}) {
    const PriorAsset asset = SmallAsset(gaussian);
    const std::string bytes = WritePriorAsset(asset);
    EXPECT_EQ(bytes.size() % 8, 0u);
    const PriorAsset back = ReadPriorAsset(bytes, "p.wprior");
    EXPECT_EQ(WritePriorAsset(back), bytes);
    EXPECT_EQ(back.training_poses, 1234u);
    EXPECT_EQ(back.layout.DofName(4), "joint1.ry");
    EXPECT_EQ(back.layout.dofs()[5].upper, 6.0);
    EXPECT_EQ(back.gaussian.has_value(), gaussian);
    const Eigen::VectorXd x = Eigen::VectorXd::Constant(6, 0.3);
    EXPECT_EQ(back.mfa.LogDensity(x)[0], asset.mfa.LogDensity(x)[0]);
  }
}

TEST(PriorAsset, HeaderLayoutIsAsDocumented) {
  const std::string bytes = WritePriorAsset(SmallAsset());
  EXPECT_EQ(bytes.substr(0, 8), "WAVPRIOR");
  std::uint32_t u32;
  std::uint64_t u64;
  std::memcpy(&u32, bytes.data() + 8, 4);
  EXPECT_EQ(u32, 1u);  // version
  std::memcpy(&u32, bytes.data() + 12, 4);
  EXPECT_EQ(u32, 64u);  // header size
  std::memcpy(&u64, bytes.data() + 16, 8);
  EXPECT_EQ(u64, bytes.size());
  std::memcpy(&u32, bytes.data() + 32, 4);
  EXPECT_EQ(u32, 6u);  // r
  std::memcpy(&u32, bytes.data() + 36, 4);
  EXPECT_EQ(u32, 3u);  // K
  std::memcpy(&u32, bytes.data() + 40, 4);
  EXPECT_EQ(u32, 2u);  // q
  std::memcpy(&u32, bytes.data() + bytes.size() - 8, 4);
  EXPECT_EQ(u32, Crc32(bytes.data(), bytes.size() - 8));
}

// The training skeleton of SmallAsset's layout (a root, then joint0 and joint1 with rx, ry, rz).
Skeleton SmallSkeleton(int joints = 2) {
  Skeleton s;
  s.joints.resize(static_cast<std::size_t>(joints + 1));
  s.joints[0].name = "root";
  for (ChannelType t : {ChannelType::kTranslationX, ChannelType::kTranslationY, ChannelType::kTranslationZ}) s.channels.push_back({0, t});
  for (int j = 1; j <= joints; ++j) {
    s.joints[static_cast<std::size_t>(j)].name = "joint" + std::to_string(j - 1);
    s.joints[static_cast<std::size_t>(j)].parent = j - 1;
    s.joints[static_cast<std::size_t>(j)].rest.translation = {0.0f, 0.3f, 0.0f};
    for (ChannelType t : {ChannelType::kEulerX, ChannelType::kEulerY, ChannelType::kEulerZ}) s.channels.push_back({j, t});
  }
  EXPECT_EQ(s.Finalize(), "");
  return s;
}

TEST(PriorAsset, TheTrainingSkeletonRoundTripsAndMustHaveThePriorsDofs) {
  PriorAsset asset = SmallAsset();
  asset.skeleton_section = WriteSkeletonSection(SmallSkeleton(), 1.0);
  const std::string bytes = WritePriorAsset(asset);
  const PriorAsset back = ReadPriorAsset(bytes, "s.wprior");
  EXPECT_EQ(back.skeleton_section, asset.skeleton_section);
  EXPECT_EQ(WritePriorAsset(back), bytes);
  Skeleton s;
  ASSERT_TRUE(PriorSkeleton(back, &s));
  EXPECT_EQ(s.joint_count(), 3);
  EXPECT_EQ(s.joints[2].name, "joint1");
  EXPECT_FALSE(PriorSkeleton(SmallAsset(), &s)) << "an asset without one";
  for (std::size_t cut = bytes.size() - 40; cut < bytes.size(); ++cut) EXPECT_THROW(ReadPriorAsset(bytes.substr(0, cut), "s.wprior"), ImportError);
  asset.skeleton_section = WriteSkeletonSection(SmallSkeleton(1), 1.0);  // one joint short of the layout
  try {
    ReadPriorAsset(WritePriorAsset(asset), "s.wprior");
    ADD_FAILURE() << "a skeleton of other DOFs was accepted";
  } catch (const ImportError& e) {
    EXPECT_NE(std::string(e.what()).find("the skeleton's DOFs are not the prior's"), std::string::npos) << e.what();
  }
}

TEST(PriorAsset, EveryTruncationIsRejected) {
  const std::string bytes = WritePriorAsset(SmallAsset());
  for (std::size_t cut = 0; cut < bytes.size(); ++cut)
    EXPECT_THROW(ReadPriorAsset(bytes.substr(0, cut), "cut.wprior"), ImportError) << cut;
}

TEST(PriorAsset, EveryFlippedByteIsRejected) {
  const std::string bytes = WritePriorAsset(SmallAsset());
  for (std::size_t i = 0; i < bytes.size() - 4; ++i) {  // the last 4 bytes are padding
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    EXPECT_THROW(ReadPriorAsset(bad, "flip.wprior"), ImportError) << i;
  }
}

TEST(PriorAsset, InconsistentFieldsWithAValidChecksumAreRejected) {
  const std::string good = WritePriorAsset(SmallAsset());
  auto expect = [&](std::size_t offset, const void* value, std::size_t size, const std::string& fragment) {
    std::string bad = good;
    std::memcpy(bad.data() + offset, value, size);
    RefreshChecksum(bad);
    try {
      ReadPriorAsset(bad, "bad.wprior");
      ADD_FAILURE() << fragment;
    } catch (const ImportError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.wprior:byte "), std::string::npos) << e.what();
    }
  };
  const std::uint32_t big = 1u << 30, seven = 7, two = 2;
  expect(8, &seven, 4, "version 7");
  expect(32, &big, 4, "dimension");
  expect(36, &big, 4, "component count");
  expect(40, &seven, 4, "factor count");
  expect(36, &two, 4, "do not add up");
  const double nan = std::nan(""), negative = -1.0;
  // The first component's weight sits after the DOF table.
  const std::size_t first_component = good.size() - 8 - 8 * (1 + 6 + 36) - 3 * 8 * (2 + 12 + 12);
  expect(first_component, &nan, 8, "not finite");
  expect(first_component, &negative, 8, "weight must be positive");
  expect(first_component + 8, &negative, 8, "log-determinant disagrees");
  // Finite but out of range: a solve with them would give NaN energies.
  const double huge = 1e308, tiny = 1e-300;
  expect(first_component + 16, &huge, 8, "component mean");
  expect(first_component + 16 + 8 * 6, &tiny, 8, "component psi");
  const std::uint64_t wrong_hash = 99;
  expect(24, &wrong_hash, 8, "layout hash");
  expect(0, "WAVPRIOX", 8, "bad magic");
}

}  // namespace
}  // namespace wavanim

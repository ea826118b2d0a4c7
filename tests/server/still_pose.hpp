#pragma once
// The pose a still of GET /v1/render carries (PNG iTXt, JPEG/WebP XMP; docs/api.md), as JSON.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "voxel/codec/metadata.hpp"

namespace voxel::test {

// The still's pose; a failed expectation and null when `body` carries none.
inline nlohmann::json pose_of(const std::string& body) {
  auto text = codec::read_pose_text(reinterpret_cast<const std::uint8_t*>(body.data()), body.size());
  EXPECT_TRUE(text);
  return text ? nlohmann::json::parse(*text) : nlohmann::json();
}

}  // namespace voxel::test

#pragma once
// Images on disk for the stereo tools: PNG in (any PNG cairo reads; colour converted to gray with
// Rec. 601 weights) and PFM out (float, bottom-to-top rows, little endian: scale -1).
#include <optional>
#include <string>

#include "cairn/common/result.h"
#include "cairn/perception/walsh_stereo.h"

namespace cairn::render {

Result<perception::GrayImage> LoadGrayPng(const std::string& path);
Status WritePfm(const perception::GrayImage& image, const std::string& path);
Result<perception::GrayImage> ReadPfm(const std::string& path);

}  // namespace cairn::render

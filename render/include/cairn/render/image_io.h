#pragma once
// Images on disk for the stereo tools: PNG in (any PNG cairo reads; colour converted to gray with
// Rec. 601 weights) and PFM out (float, bottom-to-top rows, little endian: scale -1).
#include <optional>
#include <string>

#include "cairn/perception/walsh_stereo.h"

namespace cairn::render {

std::optional<perception::GrayImage> LoadGrayPng(const std::string& path, std::string* error);
bool WritePfm(const perception::GrayImage& image, const std::string& path, std::string* error);
std::optional<perception::GrayImage> ReadPfm(const std::string& path, std::string* error);

}  // namespace cairn::render

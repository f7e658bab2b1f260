#pragma once
// gtest helpers for cairn::Status / cairn::Result<T>: `ASSERT_TRUE(IsOk(Parse(text, &msg)))` fails
// with the error's message (absl's IsOk matcher, without gmock).
#include <gtest/gtest.h>

#include "cairn/common/result.h"

namespace cairn::testing {

inline ::testing::AssertionResult IsOk(const Status& status) {
  if (status.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << status.message();
}

template <typename T>
::testing::AssertionResult IsOk(const Result<T>& result) {
  if (result.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << result.message();
}

}  // namespace cairn::testing

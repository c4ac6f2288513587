// engine/core/error: InputError's message forms.

#include "engine/core/error.hpp"

#include <gtest/gtest.h>

namespace olp {
namespace {

TEST(InputError, FileAndLine) {
  const InputError e("cells/pallet.olp", 42, "OBJECT POSITIONS: expected 7 fields");
  EXPECT_STREQ(e.what(), "cells/pallet.olp:42: OBJECT POSITIONS: expected 7 fields");
  EXPECT_EQ(e.file(), "cells/pallet.olp");
  EXPECT_EQ(e.line(), 42);
  EXPECT_EQ(e.message(), "OBJECT POSITIONS: expected 7 fields");
}

TEST(InputError, FileWithoutLine) {
  const InputError e("a.robot", 0, "cannot read the file");
  EXPECT_STREQ(e.what(), "a.robot: cannot read the file");
  EXPECT_EQ(e.line(), 0);
}

TEST(InputError, MessageOnly) {
  const InputError e("--joints: expected 5 values, got 2");
  EXPECT_STREQ(e.what(), "--joints: expected 5 values, got 2");
  EXPECT_EQ(e.file(), "");
  EXPECT_EQ(e.line(), 0);
  const InputError f("", 3, "no file");
  EXPECT_STREQ(f.what(), "no file");
}

}  // namespace
}  // namespace olp

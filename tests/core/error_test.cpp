#include "engine/core/error.h"

#include <gtest/gtest.h>

namespace hapticd {
namespace {

TEST(SourceLocation, FormatsWhatIsKnown) {
  EXPECT_EQ((SourceLocation{"a.yaml", 3, 7}).str(), "a.yaml:3:7");
  EXPECT_EQ((SourceLocation{"a.yaml", 3, 0}).str(), "a.yaml:3");
  EXPECT_EQ((SourceLocation{"", 0, 0}).str(), "<input>");
}

TEST(InputError, MessageStartsWithLocation) {
  const InputError e({"scene.yaml", 12, 5}, "unknown key 'stifness'");
  EXPECT_STREQ(e.what(), "scene.yaml:12:5: unknown key 'stifness'");
  EXPECT_EQ(e.where().line, 12);
}

}  // namespace
}  // namespace hapticd

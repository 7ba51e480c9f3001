#include <mesotile/core/error.h>

#include <gtest/gtest.h>

using namespace mesotile;

TEST(Error, MessageNamesFileLineIdAndExpectation) {
  const Error error(ErrorId::ParseError, "materials/bricks.toml", 12, "unknown key 'dpeth'", "one of: depth, repeat");
  EXPECT_EQ(error.id(), ErrorId::ParseError);
  EXPECT_EQ(error.file(), "materials/bricks.toml");
  EXPECT_EQ(error.line(), 12);
  EXPECT_STREQ(error.what(),
               "materials/bricks.toml:12: error[parse-error]: unknown key 'dpeth' (expected: one of: depth, repeat)");
}

TEST(Error, OmitsWhatIsUnknown) {
  EXPECT_STREQ(Error(ErrorId::GLContext, "", "no display").what(), "error[gl-context]: no display");
  EXPECT_STREQ(Error(ErrorId::FileNotFound, "a.png", "missing").what(), "a.png: error[file-not-found]: missing");
}

TEST(Error, EveryIdHasADistinctStableName) {
  std::set<std::string> names;
#define MESOTILE_ERROR_NAME(id, name)                    \
  EXPECT_STREQ(error_id_name(ErrorId::id), name);        \
  EXPECT_TRUE(names.insert(name).second) << name;
  MESOTILE_ERROR_IDS(MESOTILE_ERROR_NAME)
#undef MESOTILE_ERROR_NAME
}

TEST(ErrorDeathTest, AssertionNamesConditionFileAndLine) {
  EXPECT_DEATH(MESOTILE_ASSERT(1 + 1 == 3, "arithmetic"), "error_test.cpp:[0-9]+: mesotile bug: assertion '1 \\+ 1 == 3' failed: arithmetic");
}

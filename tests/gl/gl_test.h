// One headless GL context for every test of a GL test binary.
#pragma once

#include <mesotile/core/log.h>
#include <mesotile/render/context.h>

#include <gtest/gtest.h>

namespace mesotile::test {

class GLTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!context()) context() = render::GLContext::create({.kind = render::ContextKind::Headless});
    context()->make_current();
  }
  static std::unique_ptr<render::GLContext>& context() {
    static std::unique_ptr<render::GLContext> instance;
    return instance;
  }
};

}  // namespace mesotile::test

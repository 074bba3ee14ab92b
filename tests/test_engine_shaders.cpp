// Every embedded shader compiles and links on the headless driver (Mesa llvmpipe here).
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "gl.h"
#include "headless_context.h"
#include "renderer.h"
#include "shader_library.h"
#include "shader_program.h"

namespace bsc::engine {
namespace {

TEST(EngineShaders, EveryShaderFileIsEmbedded) {
  const auto names = shader_names();
  const std::set<std::string> found(names.begin(), names.end());
  for (const char* name : {"mesh.vert", "mesh.frag", "points.vert", "points.frag",
                           "lines.vert", "lines.frag", "background.vert", "background.frag"})
    EXPECT_TRUE(found.count(name)) << name;
  for (auto name : names) {
    const auto source = find_shader_source(name);
    ASSERT_TRUE(source);
    EXPECT_EQ(source->rfind("#version 330 core", 0), 0u)
        << name << " must start with #version 330 core";
  }
  EXPECT_FALSE(find_shader_source("missing.frag"));
}

TEST(EngineShaders, AllProgramsCompileAndLinkHeadless) {
  auto context = create_headless_context();
  const GlInfo info = gl_info();
  std::cout << context->api_name() << ": " << info.renderer << ", OpenGL " << info.version << "\n";
  EXPECT_NO_THROW(Renderer renderer);  // builds every program the renderer draws with
  EXPECT_NO_THROW(ShaderProgram("mesh.vert", "mesh.frag", {"v_world_position"}));
  try {
    ShaderProgram bad("mesh.vert", "no_such.frag");
    FAIL() << "a missing shader must throw";
  } catch (const GlError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such.frag"), std::string::npos);
  }
  check_gl("after compiling");
}

}  // namespace
}  // namespace bsc::engine

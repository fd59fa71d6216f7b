// resources/ compiled in: the embedded bytes are the files' bytes, every
// shader is GLSL 3.30 core, and the bundled font is the one in the tree.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "resources/embedded.h"

namespace locstudio {
namespace {

std::string ReadSourceFile(const std::string& relative) {
  std::ifstream in(std::filesystem::path(LOCSTUDIO_RESOURCES_DIR) / relative, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

TEST(EmbeddedResourcesTest, EveryEmbeddedFileHasTheBytesOfItsSource) {
  const auto paths = resources::List();
  ASSERT_GE(paths.size(), 14u);
  for (std::string_view path : paths) {
    const std::string_view bytes = resources::Find(path);
    EXPECT_EQ(bytes, ReadSourceFile(std::string(path))) << path;
    EXPECT_EQ(bytes.data()[bytes.size()], '\0') << path;  // usable as a C string
    if (path.substr(0, 8) == "shaders/") {
      EXPECT_EQ(bytes.substr(0, 17), "#version 330 core") << path;
    }
  }
  EXPECT_GT(resources::Find("fonts/DejaVuSans.ttf").size(), 700000u);
  EXPECT_TRUE(resources::Find("shaders/none.frag").empty());
}

}  // namespace
}  // namespace locstudio

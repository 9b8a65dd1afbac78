// docs/job_reference.md is what `brisance schema job --markdown` prints: the committed reference
// follows the schema the engine validates with.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>

#include "engine/io/job_reference.h"
#include "engine/io/job_schema.h"

namespace brisance {
namespace {

TEST(JobReference, CommittedFileIsUpToDate) {
  std::ifstream in(BRISANCE_SOURCE_DIR "/docs/job_reference.md", std::ios::binary);
  ASSERT_TRUE(in) << "docs/job_reference.md is missing";
  const std::string committed((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(committed == job_reference_markdown())
      << "docs/job_reference.md is out of date; regenerate it with\n"
         "  build/engine/brisance schema job --markdown > docs/job_reference.md";
}

TEST(JobReference, EveryFieldHasARowWithItsDefault) {
  const std::string md = job_reference_markdown();
  for (const char* row : {"| `scene.kind` | `\"box\"` | one of \"box\", \"cylinder\", \"crack_cube\", \"disk\" |",
                          "| `material.E_GPa` | `19.7` |", "| `scene.crack.width_mm` |", "| `seed` | `1` |"})
    EXPECT_NE(md.find(row), std::string::npos) << row;
  EXPECT_NE(md.find("*Applies when load.kind is borehole.*"), std::string::npos);
  // A nested object's fields carry the object's condition.
  EXPECT_NE(md.find("| `scene.crack.width_mm` | `1.0` | a number > 0 and <= 10000 (mm) | *Applies when scene.kind "
                    "is crack_cube.*"),
            std::string::npos);
  // Sections in the schema's order, as a reader meets them.
  EXPECT_LT(md.find("## scene"), md.find("## material"));
  EXPECT_LT(md.find("## material"), md.find("## load"));
}

}  // namespace
}  // namespace brisance

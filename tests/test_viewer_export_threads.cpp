// The viewer's background export: it writes a rig of the ready frames that reads back
// with those frames; a cancelled export writes nothing; the UI thread polls it freely.
// (Label "threads": run under ThreadSanitizer too.)
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "gltf_import.h"
#include "job.h"
#include "mesh_io.h"
#include "rig_exporter.h"
#include "test_support.h"
#include "voxel_shapes.h"

namespace bsc::viewer {
namespace {

struct Prepared {
  std::shared_ptr<const SourceResult> source;
  std::vector<std::shared_ptr<const FrameResult>> frames;
};

// A star and two scaled copies of it, one frame left "not ready" (null).
Prepared prepare(const test::TempDir& dir) {
  const Mesh star = test::star(5, 6);
  write_obj(dir / "f0.obj", star);
  CancelToken cancel;
  Prepared p;
  p.source = prepare_source((dir / "f0.obj").string(), {}, cancel);
  for (int i = 0; i < 3; ++i) {
    Mesh scaled = star;
    scaled.V *= 1.0 + 0.1 * i;
    std::string name = std::to_string(i);
    name.insert(name.begin(), 'f');
    p.frames.push_back(i == 1 ? nullptr : process_frame(*p.source, i, name, scaled, {}, cancel));
  }
  return p;
}

TEST(ViewerExport, WritesTheReadyFramesInTheBackground) {
  test::TempDir dir;
  const Prepared p = prepare(dir);
  ASSERT_TRUE(p.frames[0]->ok() && p.frames[2]->ok()) << p.frames[0]->error << p.frames[2]->error;
  RigExporter exporter;
  const auto out = dir / "sub" / "rig.glb";
  ASSERT_TRUE(exporter.start(p.source, p.frames, {}, out));
  EXPECT_FALSE(exporter.start(p.source, p.frames, {}, out)) << "one export at a time";
  while (exporter.busy()) (void)exporter.status();  // the UI thread polling
  exporter.wait();
  ASSERT_TRUE(exporter.succeeded()) << exporter.status();
  EXPECT_NE(exporter.status().find("2 frames"), std::string::npos) << exporter.status();
  const Rig rig = import_rig_gltf(out);
  EXPECT_EQ(rig.frames.size(), 2u);
  // The source's skeleton, and helper bones after it (read back as helpers).
  EXPECT_EQ(rig.skeleton.skeleton_size(), p.source->skeleton.size());
  EXPECT_EQ(rig.skeleton.without_helpers().parents(), p.source->skeleton.parents());
  EXPECT_EQ(rig.bind_mesh.num_vertices(), p.source->mesh.num_vertices());
}

TEST(ViewerExport, CancelledExportWritesNothingAndNothingReadyIsRefused) {
  test::TempDir dir;
  const Prepared p = prepare(dir);
  RigExporter exporter;
  EXPECT_FALSE(exporter.start(p.source, {nullptr, nullptr}, {}, dir / "none.glb"));
  EXPECT_FALSE(exporter.succeeded());
  JobOptions slow;
  slow.refine.iterations = 1000;  // long enough to be cancelled while refining
  ASSERT_TRUE(exporter.start(p.source, p.frames, slow, dir / "rig.glb"));
  exporter.cancel();
  exporter.wait();
  EXPECT_FALSE(exporter.succeeded());
  EXPECT_NE(exporter.status().find("cancelled"), std::string::npos) << exporter.status();
  EXPECT_FALSE(std::filesystem::exists(dir / "rig.glb"));
  // Destroying an exporter mid-run cancels and joins it.
  {
    RigExporter doomed;
    ASSERT_TRUE(doomed.start(p.source, p.frames, slow, dir / "doomed.glb"));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "doomed.glb"));
}

}  // namespace
}  // namespace bsc::viewer

// Renderer::update(snapshot) allocates nothing after its first call: counted
// by replacing the global operator new in this test binary, over frames that
// move the tool, turn the vase, dent the fabric and grow the glaze. (The GL
// driver's own C allocations are not counted: they are the driver's.)
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <new>

#include "engine/model.hpp"
#include "engine/render/renderer.hpp"
#include "engine/scene/scene.hpp"
#include "engine/snapshot.hpp"
#include "tests/engine/render/gl_test.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Every form is replaced, so that memory from any of them (the GL driver's
// LLVM JIT is C++ and uses the nothrow and aligned forms) goes back through
// the same free() and ASan sees no new/free mismatch.
namespace {
void* counted(std::size_t n, std::size_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  n = n ? n : 1;
  if (align <= alignof(std::max_align_t)) return std::malloc(n);
  return std::aligned_alloc(align, (n + align - 1) / align * align);
}
void* counted_or_throw(std::size_t n, std::size_t align) {
  if (void* p = counted(n, align)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted_or_throw(n, 0); }
void* operator new[](std::size_t n) { return counted_or_throw(n, 0); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n, 0); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }

namespace heritage::render {
namespace {

class LiveUpdateAllocationTest : public testing::GlTest {};

TEST_F(LiveUpdateAllocationTest, UpdateAllocatesNothingAfterTheFirstFrame) {
  // The combined scene has every moving part: turntable, glaze, fabric, tool.
  auto scene = engine::load_scene(heritage::testing::source_dir() / "protocols" / "scenes" / "combined_test.json");
  ASSERT_TRUE(scene.ok()) << scene.error().message();
  auto model = engine::Model::build(*scene);
  ASSERT_TRUE(model.ok()) << model.error().message();
  RenderSceneOptions opts;
  opts.fabric_resolution = 48;
  opts.thread_map_resolution = 128;
  opts.albedo_width = 128;
  opts.albedo_height = 64;
  auto renderer = Renderer::create(build_render_scene(*scene, {}, opts));
  ASSERT_TRUE(renderer.ok()) << renderer.error().message();
  engine::Snapshot snap = engine::make_snapshot(*model);
  ASSERT_GT(snap.fabric_nodes_per_side, 0);
  ASSERT_GT(snap.glaze_width, 0);
  (*renderer)->update(snap);  // the first frame may size its buffers
  const long before = g_allocations.load();
  for (int frame = 1; frame <= 20; ++frame) {
    snap.tool_m += glm::dvec3(0.0005, 0.0, 0.0);
    snap.vase_angle_rad += 0.02;
    for (std::size_t i = 0; i < snap.fabric_displacement_m.size(); ++i)
      snap.fabric_displacement_m[i] = -1e-4f * static_cast<float>(frame) * static_cast<float>(i % 7);
    for (std::size_t i = 0; i < snap.glaze_thickness_m.size(); i += 3)
      snap.glaze_thickness_m[i] += 2e-6f;
    (*renderer)->update(snap);
  }
  glFinish();
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace heritage::render

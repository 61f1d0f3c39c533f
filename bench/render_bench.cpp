// The cost of each lighting effect, and frames per second for a million triangles (OSMesa, llvmpipe).
// A frame includes uploading the mesh into buffer objects (it crosses into the driver every frame) and, on the
// shader path, compiling the plan's GLSL; the context is created once, outside the timed loop.
#include <benchmark/benchmark.h>

#include "normals/shading/render.h"

namespace normals::bench {
namespace {

using namespace shading;

Scene sphere_scene(int resolution, int size) {
  Scene scene = notes_example_scene();
  scene.camera.width = scene.camera.height = size;
  scene.lights[0].specular = {0, 0, 0, 1};
  SceneObject object;
  object.source.surface = "sphere";
  object.source.tessellation = "ico";
  object.source.resolution = resolution;
  object.front.diffuse = {1, 0.8, 0, 1};
  object.back = object.front;
  scene.objects = {object};
  return scene;
}

// Effects added one at a time, each on top of the previous ones.
enum Effect : int { diffuse, specular, point, attenuation, spot, three_lights, two_sided, local_viewer, per_pixel };
const char* const effect_names[] = {"directional diffuse", "+ specular",     "+ point light",
                                    "+ attenuation",       "+ spot",         "+ 3 lights",
                                    "+ two-sided",         "+ local viewer", "+ per-pixel (phong)"};

Scene with_effects(int up_to) {
  Scene s = sphere_scene(300, 512);  // frequency 50: 50k triangles
  s.lights[0].position = {1, 2, 3, 0};
  if (up_to >= specular) {
    s.lights[0].specular = {1, 1, 1, 1};
    s.objects[0].front.specular = {1, 1, 1, 1};
    s.objects[0].front.shininess = 60;
  }
  if (up_to >= point) (*s.lights[0].position)[3] = 1;
  if (up_to >= attenuation) s.lights[0].quadratic_attenuation = 0.05;
  if (up_to >= spot) {
    s.lights[0].spot_cutoff = 40;
    s.lights[0].spot_direction = {-1, -2, -3};
  }
  if (up_to >= three_lights) {
    s.lights.push_back(default_light(1));
    s.lights.push_back(default_light(2));
    s.lights[1].position = {-2, 1, 1, 1};
    s.lights[1].diffuse = {0.3, 0.3, 1, 1};
    s.lights[2].position = {0, -1, 1, 0};
    s.lights[2].diffuse = {0.2, 0.2, 0.2, 1};
  }
  if (up_to >= two_sided) s.two_sided = true;
  if (up_to >= local_viewer) s.local_viewer = true;
  if (up_to >= per_pixel) s.shading = ShadingMode::phong;
  return s;
}

void effect_cost(benchmark::State& state) {
  const int effect = static_cast<int>(state.range(0));
  const RenderPath path = state.range(1) ? RenderPath::shader : RenderPath::fixed_function;
  const Scene scene = with_effects(effect);
  const EffectPlan plan = make_plan(scene);
  const auto objects = prepare_objects(scene, plan);
  OffscreenRenderer renderer(scene.camera.width, scene.camera.height);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene, plan, objects, path));
  state.SetLabel(std::string(effect_names[effect]) + (path == RenderPath::shader ? ", shader" : ", fixed function"));
}

void million_triangles(benchmark::State& state) {
  // Frequency 224: 20 * 224^2 = 1,003,520 triangles, 1024 x 1024.
  const RenderPath path = state.range(0) ? RenderPath::shader : RenderPath::fixed_function;
  Scene scene = sphere_scene(6 * 224, 1024);
  scene.shading = state.range(1) ? ShadingMode::phong : ShadingMode::gouraud;
  const EffectPlan plan = make_plan(scene);
  const auto objects = prepare_objects(scene, plan);
  OffscreenRenderer renderer(scene.camera.width, scene.camera.height);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(scene, plan, objects, path));
  state.counters["triangles"] = static_cast<double>(objects[0].triangles.size() / 3);
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.SetLabel(std::string(scene.shading == ShadingMode::phong ? "phong, " : "gouraud, ") +
                 (path == RenderPath::shader ? "shader" : "fixed function"));
}

}  // namespace

BENCHMARK(effect_cost)
    ->ArgsProduct({{diffuse, specular, point, attenuation, spot, three_lights, two_sided, local_viewer}, {0, 1}})
    ->Args({per_pixel, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(million_triangles)->Args({0, 0})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace normals::bench

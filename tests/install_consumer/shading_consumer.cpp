// The installed shading component: a UV sphere lit by the course notes' scene, rendered offscreen to the PNG
// named on the command line; prints the centre pixel.
#include <cstdio>

#include "normals/shading/render.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  normals::shading::Scene scene = normals::shading::notes_example_scene();
  scene.camera.width = scene.camera.height = 64;
  normals::shading::SceneObject sphere;
  sphere.front = sphere.back = normals::shading::notes_material();
  scene.objects = {sphere};
  const normals::shading::EffectPlan plan = normals::shading::make_plan(scene);
  const normals::shading::Image image = normals::shading::render(
      scene, plan, normals::shading::prepare_objects(scene, plan), normals::shading::RenderPath::fixed_function);
  normals::shading::write_png(argv[1], image);
  const std::uint8_t* centre = image.pixel(32, 32);
  std::printf("%d %d %d\n", centre[0], centre[1], centre[2]);
  return centre[0] > 50 ? 0 : 1;
}

// The shading stage: the CPU equation against Mesa's fixed function, the shader path against both, the plan.
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "normals/io/file_normals.h"
#include "normals/shading/demo.h"
#include "normals/shading/exact_render.h"
#include "normals/shading/lighting.h"
#include "normals/shading/preview.h"
#include "normals/shading/render.h"
#include "normals/shading/scene_file.h"
#include "test_support.h"

namespace normals::shading {
namespace {

constexpr int size = 128;
constexpr int step = 4;  // one probe triangle every 4 pixels

Material shiny_material() {
  Material m;
  m.ambient = {0.2, 0.25, 0.3, 1};
  m.diffuse = {0.9, 0.6, 0.3, 1};
  m.specular = {0.8, 0.8, 0.8, 1};
  m.shininess = 20;
  return m;
}

Scene base_scene() {
  Scene scene;
  scene.camera.width = scene.camera.height = size;
  SceneObject object;
  object.front = shiny_material();
  object.back = object.front;
  object.back.diffuse = {0.2, 0.5, 0.9, 1};
  scene.objects = {object};
  return scene;
}

// Tiny flat-shaded triangles, one around the centre of every 4th pixel of the plane z = 0, each with its own
// normal (all over the sphere, so some face away from every light); with `back_faces` every other one is
// wound clockwise. A flat triangle's colour is its last vertex's lit colour, which the CPU computes alike.
struct Probe {
  DrawableObject object;
  std::vector<bool> clockwise;
};

Probe make_probe(const Scene& scene, bool back_faces) {
  Probe probe;
  std::mt19937 random(7);
  std::normal_distribution<double> gaussian;
  const double half_height = std::tan(scene.camera.fov_y_degrees * std::numbers::pi / 360) * 3;  // at z = 0
  const double pixel = 2 * half_height / size;
  for (int j = step / 2; j < size; j += step)
    for (int i = step / 2; i < size; i += step) {
      const double x = -half_height + (i + 0.5) * pixel, y = half_height - (j + 0.5) * pixel;
      Vec3d n = normalized_or_zero(Vec3d{gaussian(random), gaussian(random), gaussian(random)});
      if (n.z < -0.3) n.z = -n.z;  // mostly towards the camera, some grazing or away
      const bool clockwise = back_faces && ((i / step + j / step) % 2 == 1);
      Vec3d a{x - 1.2 * pixel, y - 1.2 * pixel, 0}, b{x + 1.2 * pixel, y - 1.2 * pixel, 0}, c{x, y + 1.4 * pixel, 0};
      if (clockwise) std::swap(a, b);
      for (const Vec3d& p : {a, b, c}) {
        probe.object.triangles.push_back(static_cast<std::uint32_t>(probe.object.positions.size()));
        probe.object.positions.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)});
        probe.object.normals.push_back({static_cast<float>(n.x), static_cast<float>(n.y), static_cast<float>(n.z)});
      }
      probe.clockwise.push_back(clockwise);
    }
  return probe;
}

struct Conformance {
  int max_difference = 0;
  std::size_t probes = 0, lit_probes = 0;  // lit: not background
};

// Renders the probe and compares each triangle's centre pixel with the CPU's colour of its last vertex.
Conformance check(Scene scene, const Transform& transform, bool back_faces, RenderPath path) {
  scene.shading = ShadingMode::flat;
  scene.objects[0].transform = transform;
  Probe probe = make_probe(scene, back_faces);
  probe.object.model = transform.matrix();
  probe.object.front = scene.objects[0].front;
  probe.object.back = scene.objects[0].back;
  const EffectPlan plan = make_plan(scene);
  const DrawableObject objects[] = {probe.object};
  const Image image = render(scene, plan, objects, path);

  const LightingSetup setup = eye_space_lighting(scene);
  const Matrix4 model_view = multiply(view_matrix(scene.camera), probe.object.model);
  const Matrix4 clip = multiply(projection_matrix(scene.camera), model_view);
  Conformance result;
  for (std::size_t t = 0; t < probe.clockwise.size(); ++t) {
    const auto f = [](Vec3f v) { return Vec3d{v.x, v.y, v.z}; };
    const Vec3d last = f(probe.object.positions[3 * t + 2]);
    Vec3d centre{};
    for (int k = 0; k < 3; ++k) centre += (1.0 / 3) * f(probe.object.positions[3 * t + k]);
    const Vec3d n = f(probe.object.normals[3 * t + 2]);
    // Window position of the centre: clip = P V M p, then the viewport (row 0 at the top).
    const Vec3d c = transform_point(clip, centre);
    const double w = clip[3] * centre.x + clip[7] * centre.y + clip[11] * centre.z + clip[15];
    const int px = static_cast<int>(std::floor((c.x / w + 1) / 2 * size));
    const int py = static_cast<int>(std::floor((1 - c.y / w) / 2 * size));
    if (px < 0 || py < 0 || px >= size || py >= size) continue;
    Vec3d eye_normal = normalized_or_zero(transform_normal(model_view, n));
    // The facing GL sees: transform_normal may flip the winding with a mirror; none is used here.
    const bool back = probe.clockwise[t];
    const Material& material = back && scene.two_sided ? probe.object.back : probe.object.front;
    if (back && scene.two_sided) eye_normal = -eye_normal;
    const Rgba expected = shade(setup, material, transform_point(model_view, last), eye_normal);
    const std::uint8_t* pixel = image.pixel(px, py);
    ++result.probes;
    result.lit_probes += pixel[0] + pixel[1] + pixel[2] > 0;
    for (int k = 0; k < 3; ++k)
      result.max_difference = std::max(result.max_difference, std::abs(int{pixel[k]} - int{to_byte(expected[k])}));
  }
  return result;
}

struct Configuration {
  const char* name;
  Scene scene;
  Transform transform;
  bool back_faces = false;
};

std::vector<Configuration> configurations() {
  std::vector<Configuration> all;
  {
    Scene s = base_scene();
    s.lights[0].position = {0.3, 0.5, 1, 0};
    all.push_back({"directional", s, {}});
  }
  {
    Scene s = base_scene();
    s.lights[0].position = {1, 1, 2, 1};
    s.lights[0].constant_attenuation = 0.5;
    s.lights[0].linear_attenuation = 0.3;
    s.lights[0].quadratic_attenuation = 0.1;
    all.push_back({"point with attenuation", s, {}});
  }
  {
    Scene s = base_scene();
    s.lights[0].position = {0.2, 0, 2, 1};
    s.lights[0].spot_direction = {0, 0, -1};
    s.lights[0].spot_cutoff = 25;
    s.lights[0].spot_exponent = 8;
    all.push_back({"spot with cutoff and exponent", s, {}});
  }
  for (const bool local : {false, true}) {
    Scene s = base_scene();
    s.lights[0].position = {-1, 1, 2, 1};
    s.local_viewer = local;
    all.push_back({local ? "local viewer on" : "local viewer off", s, {}});
  }
  {
    Scene s = base_scene();
    s.global_ambient = {0.3, 0.2, 0.1, 1};
    s.objects[0].front.emission = {0.1, 0.05, 0.2, 1};
    s.lights = {default_light(0), default_light(1), default_light(2)};
    s.lights[0].position = {0, 1, 1, 0};
    s.lights[1].position = {1, -1, 1, 1};
    s.lights[1].diffuse = {0.2, 0.6, 0.3, 1};
    s.lights[1].ambient = {0.1, 0.1, 0.1, 1};
    s.lights[1].specular = {0.5, 0.5, 0.2, 1};
    s.lights[2].position = {-1, 0, 1, 0};
    s.lights[2].space = LightSpace::eye;
    s.lights[2].diffuse = {0.3, 0.3, 0.8, 1};
    all.push_back({"three lights, emission, global ambient, an eye-space light", s, {}});
  }
  {
    Scene s = base_scene();
    s.two_sided = true;
    s.lights[0].position = {0.5, 0.5, 1, 0};
    all.push_back({"two-sided with back faces", s, {}, true});
  }
  {
    Scene s = base_scene();
    s.lights[0].position = {0.5, 1, 2, 1};
    s.separate_specular = true;
    s.objects[0].front.specular = {1, 1, 1, 1};
    all.push_back({"separate specular", s, {}});
  }
  {
    // GL 2.1 applies the spot cone to directional lights too (only attenuation is positional): the cone at
    // (0, 0, -1) holds the light's direction 30 degrees off its axis, so the lit colour is scaled by cos^10.
    Scene s = base_scene();
    s.lights[0].position = {0.3, 0.5, 1, 0};
    s.lights[0].spot_direction = {0, 0, -1};
    s.lights[0].spot_cutoff = 40;
    s.lights[0].spot_exponent = 10;
    all.push_back({"spot on a directional light", s, {}});
  }
  {
    // A camera off the z axis (30 degrees up; the probe turned to face it): GL's default position (a
    // headlight) and spot direction are in eye space, not the world's.
    Scene s = base_scene();
    s.camera.eye = {0, 1.5, 3 * std::cos(std::numbers::pi / 6)};
    Transform facing;
    facing.rotate_axis = {1, 0, 0};
    facing.rotate_degrees = -30;
    s.lights[0].position.reset();
    s.lights[0].spot_direction.reset();
    s.lights[0].spot_cutoff = 60;
    s.lights[0].spot_exponent = 2;
    all.push_back({"default position and spot direction, camera off the axis", s, facing});
    Scene w = s;
    w.lights[0].position = {1, 1, 1, 0};  // given in world space; its spot direction still GL's, in eye space
    all.push_back({"world position, default spot direction, camera off the axis", w, facing});
  }
  {
    Scene s = base_scene();
    s.lights[0].position = {0.4, 0.3, 1, 0};
    Transform t;
    t.scale = {1.3, 1.1, 2.0};  // never below 1 in the image plane, so each probe still covers its pixel
    t.rotate_axis = {0, 0, 1};
    t.rotate_degrees = 20;
    all.push_back({"non-uniform scale", s, t});
  }
  return all;
}

TEST(Shading, CpuEquationMatchesMesaFixedFunctionWithinOneLevel) {
  for (const Configuration& c : configurations()) {
    const Conformance r = check(c.scene, c.transform, c.back_faces, RenderPath::fixed_function);
    EXPECT_GT(r.probes, 600u) << c.name;              // of 1024; a scaled probe loses some at the borders
    EXPECT_GT(r.lit_probes, r.probes / 3) << c.name;  // the probes did see light
    EXPECT_LE(r.max_difference, 1) << c.name;
  }
}

TEST(Shading, GlDefaultsAreInEyeSpace) {
  // The default light's position is the eye's (0, 0, 1, 0) (a headlight) under any view, not the world's.
  Scene scene = base_scene();
  scene.camera.eye = {0, 1.5, 2.6};
  scene.lights[0].position.reset();
  const Vec3d n = normalized_or_zero(scene.camera.eye);  // faces the camera
  const Material m = shiny_material();
  const auto colour = [&](const Scene& s) {
    return shade(eye_space_lighting(s), m, {0, 0, -3}, transform_normal(view_matrix(s.camera), n));
  };
  Scene eye = scene, world = scene;
  eye.lights[0].position = {0, 0, 1, 0};
  eye.lights[0].space = LightSpace::eye;
  world.lights[0].position = {0, 0, 1, 0};
  EXPECT_EQ(colour(scene), colour(eye));
  EXPECT_NE(colour(scene), colour(world));
  // The default spot direction likewise: (0, 0, -1) in eye space, whatever space the light's position is in.
  scene.lights[0].position = {0, 1, 1, 0};
  scene.lights[0].spot_cutoff = 60;
  eye = scene;
  eye.lights[0].spot_direction = {0, 0, -1};
  eye.lights[0].space = LightSpace::eye;
  eye.lights[0].position = std::array<double, 4>{0, 0, 0, 0};
  const EyeLight by_default = eye_space_lighting(scene).lights[0];
  EXPECT_EQ(by_default.spot_direction, (Vec3d{0, 0, -1}));
  // The plan says so.
  const std::string explained = make_plan(scene).explain();
  EXPECT_NE(explained.find("spot           on  (cutoff below 180; it applies to directional lights too), GL's default "
                           "direction (0, 0, -1) in eye space"),
            std::string::npos)
      << explained;
  EXPECT_NE(explained.find("attenuation    off (directional: GL never attenuates it)"), std::string::npos) << explained;
}

TEST(Shading, ShaderPathMatchesTheCpuEquationInBothSpecularModels) {
  for (const SpecularModel model : {SpecularModel::blinn, SpecularModel::phong})
    for (Configuration c : configurations()) {
      c.scene.specular_model = model;
      const Conformance r = check(c.scene, c.transform, c.back_faces, RenderPath::shader);
      EXPECT_LE(r.max_difference, 1) << c.name << (model == SpecularModel::phong ? " (v.r)" : " (n.h)");
    }
}

TEST(Shading, PhongAndBlinnSpecularsDiffer) {
  // Same exponent, different highlights: up to 58-135 levels apart in the notes' probe.
  Configuration c = configurations()[3];
  const Conformance blinn = check(c.scene, c.transform, false, RenderPath::shader);
  c.scene.specular_model = SpecularModel::phong;
  const EffectPlan plan = make_plan(c.scene);
  Probe probe = make_probe(c.scene, false);
  probe.object.front = c.scene.objects[0].front;
  const DrawableObject objects[] = {probe.object};
  c.scene.shading = ShadingMode::flat;
  const Image phong = render(c.scene, make_plan(c.scene), objects, RenderPath::shader);
  c.scene.specular_model = SpecularModel::blinn;
  const Image blinn_image = render(c.scene, make_plan(c.scene), objects, RenderPath::shader);
  EXPECT_GT(compare_images(phong, blinn_image, 0).max_channel, 40);
  EXPECT_LE(blinn.max_difference, 1);
  EXPECT_EQ(plan.specular_model, SpecularModel::phong);
}

Scene sphere_scene(ShadingMode mode) {
  Scene scene = notes_example_scene();
  scene.camera.width = scene.camera.height = 256;
  SceneObject object;
  object.source.surface = "sphere";
  object.source.tessellation = "ico";
  object.source.resolution = 24;
  object.front = object.back = notes_material();
  scene.objects = {object};
  scene.shading = mode;
  return scene;
}

TEST(Shading, ShaderGouraudAndFlatMatchTheFixedFunctionImage) {
  for (const bool separate : {false, true})
    for (const ShadingMode mode : {ShadingMode::gouraud, ShadingMode::flat}) {
      Scene scene = sphere_scene(mode);
      if (separate) {
        // Saturated highlights, where adding the two colours per vertex and per fragment differ most (GL
        // interpolates primary and secondary apart): 25 levels off before.
        scene.separate_specular = true;
        scene.objects[0].front.diffuse = scene.objects[0].back.diffuse = {1, 0.9, 0.6, 1};
        scene.objects[0].front.shininess = scene.objects[0].back.shininess = 8;
      }
      const EffectPlan plan = make_plan(scene);
      const auto objects = prepare_objects(scene, plan);
      const Image fixed = render(scene, plan, objects, RenderPath::fixed_function);
      const Image shader = render(scene, plan, objects, RenderPath::shader);
      const ImageDifference d = compare_images(fixed, shader, 1);
      EXPECT_EQ(d.pixels_over, 0u) << "max difference " << d.max_channel << (separate ? ", separate specular" : "");
      // Not a blank image: the sphere covers about a fifth of it.
      const ImageDifference against_black = compare_images(fixed, make_image(256, 256), 0);
      EXPECT_GT(against_black.pixels_over, 256u * 256 / 8);
    }
}

TEST(Shading, ThePlanHasOnlyWhatTheSceneCallsFor) {
  Scene scene = sphere_scene(ShadingMode::gouraud);
  EffectPlan plan = make_plan(scene);
  ASSERT_EQ(plan.lights.size(), 1u);
  EXPECT_FALSE(plan.lights[0].spot);
  EXPECT_FALSE(plan.lights[0].attenuated);
  EXPECT_TRUE(plan.specular);
  EXPECT_EQ(vertex_shader_source(plan).find("spot"), std::string::npos);
  EXPECT_EQ(vertex_shader_source(plan).find("att"), std::string::npos);
  EXPECT_EQ(vertex_shader_source(plan).find("emission"), std::string::npos);
  EXPECT_NE(vertex_shader_source(plan).find("secondary"), std::string::npos);

  // Zero material specular: no specular code, and the same image as a zero light specular.
  scene.objects[0].front.specular = scene.objects[0].back.specular = {0, 0, 0, 1};
  plan = make_plan(scene);
  EXPECT_FALSE(plan.specular);
  EXPECT_EQ(vertex_shader_source(plan).find("secondary"), std::string::npos);
  EXPECT_EQ(vertex_shader_source(plan).find("pow"), std::string::npos);
  const auto objects = prepare_objects(scene, plan);
  const Image no_material_specular = render(scene, plan, objects, RenderPath::shader);
  Scene light_off = sphere_scene(ShadingMode::gouraud);
  light_off.lights[0].specular = {0, 0, 0, 1};
  const EffectPlan light_off_plan = make_plan(light_off);
  EXPECT_EQ(vertex_shader_source(light_off_plan), vertex_shader_source(plan));
  EXPECT_EQ(
      compare_images(render(light_off, light_off_plan, prepare_objects(light_off, light_off_plan), RenderPath::shader),
                     no_material_specular, 0)
          .max_channel,
      0);

  // A dark light is no light: the same plan and image as without it.
  Scene with_dark = sphere_scene(ShadingMode::gouraud);
  with_dark.lights.push_back(default_light(1));
  const EffectPlan dark_plan = make_plan(with_dark);
  EXPECT_EQ(dark_plan.lights.size(), 1u);
  const Scene without = sphere_scene(ShadingMode::gouraud);
  const EffectPlan without_plan = make_plan(without);
  EXPECT_EQ(compare_images(
                render(with_dark, dark_plan, prepare_objects(with_dark, dark_plan), RenderPath::fixed_function),
                render(without, without_plan, prepare_objects(without, without_plan), RenderPath::fixed_function), 0)
                .max_channel,
            0);

  // A spot light generates spot code; flat shading computes face normals only.
  Scene spot = sphere_scene(ShadingMode::flat);
  spot.lights[0].spot_cutoff = 30;
  spot.lights[0].spot_direction = {-1, -2, -3};
  const EffectPlan spot_plan = make_plan(spot);
  EXPECT_NE(vertex_shader_source(spot_plan).find("spot"), std::string::npos);
  NormalsComputed computed;
  prepare_objects(spot, spot_plan, &computed);
  EXPECT_EQ(computed.vertex, 0u);
  EXPECT_EQ(computed.corner, 0u);
  EXPECT_EQ(computed.face, 320u);  // the frequency-4 icosphere
  EXPECT_NE(spot_plan.explain().find("spot"), std::string::npos);
}

TEST(Shading, ImagesAreTopRowFirstAndRoundTripThroughPng) {
  // A light from straight above (y) lights the sphere's top: the upper rows are brighter.
  Scene scene = sphere_scene(ShadingMode::gouraud);
  scene.lights[0].position = {0, 1, 0, 0};
  scene.objects[0].front.specular = {0, 0, 0, 1};
  const EffectPlan plan = make_plan(scene);
  const Image image = render(scene, plan, prepare_objects(scene, plan), RenderPath::fixed_function);
  EXPECT_GT(int{image.pixel(128, 70)[0]}, int{image.pixel(128, 186)[0]} + 50);
  const std::string path = (std::filesystem::temp_directory_path() / "normals_shading_test.png").string();
  write_png(path, image);
  const Image back = read_png(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.width, 256);
  EXPECT_EQ(back.rgba, image.rgba);
}

TEST(Shading, SceneFilesReportTheFieldThatIsWrong) {
  const auto error = [](const std::string& text) {
    return testing::error_message([&] { parse_scene(text, "s.json", "."); });
  };
  EXPECT_EQ(error(R"({"lights": [{"position": [1, 2, 3]}]})"),
            "s.json: lights[0].position: expected an array of 4 numbers");
  EXPECT_EQ(error(R"({"camera": {"fov_y_degrees": 200}})"), "s.json: camera.fov_y_degrees: must lie in [0.001, 179]");
  EXPECT_EQ(error(R"({"shading": {"mode": "toon"}})"), "s.json: shading.mode: expected one of flat, gouraud, phong");
  EXPECT_EQ(error(R"({"objects": [{"surface": {"name": "torus"}, "materail": {}}]})"),
            "s.json: objects[0].materail: unknown field");
  EXPECT_EQ(error(R"({"lights": [{"spot_cutoff": 120}]})"),
            "s.json: lights[0].spot_cutoff: must lie in [0, 90] or be 180");
  EXPECT_EQ(error("{"),
            "s.json: not JSON: parse error at line 1, column 2: "
            "syntax error while parsing object key - unexpected end of input; expected string literal");
  EXPECT_EQ(error(std::string(5000, '[') + std::string(5000, ']')), "s.json: nested deeper than 200 levels");
  EXPECT_EQ(
      error(R"({"shading": {"weighting": "cubic"}})"),
      "s.json: shading.weighting: unknown method 'cubic' (known: uniform, area, angle, max, quadric, jet, auto), or "
      "exact");
  // Within what GL's float lighting can square (a sphere of radius 1e20 seen from 3e20 got its ambient term
  // alone), and no zero directions (a directional light of direction 0 lit nothing).
  const std::string range = "coordinates must lie within 1e+-15 (GL lights in float): rescale the scene";
  EXPECT_EQ(error(R"({"camera": {"eye": [0, 0, 3e20], "near": 1e19, "far": 1e21}})"), "s.json: camera.eye: " + range);
  EXPECT_EQ(error(R"({"camera": {"target": [-2e15, 0, 0]}})"), "s.json: camera.target: " + range);
  EXPECT_EQ(error(R"({"lights": [{"position": [1e300, 1e300, 1e300, 1]}]})"), "s.json: lights[0].position: " + range);
  EXPECT_EQ(error(R"({"lights": [{"position": [0, 0, 0, 0]}]})"), "s.json: lights[0].position: the direction is zero");
  EXPECT_EQ(error(R"({"lights": [{"spot_direction": [0, 0, 0], "spot_cutoff": 10}]})"),
            "s.json: lights[0].spot_direction: the direction is zero");
  EXPECT_EQ(error(R"({"objects": [{"surface": {"name": "sphere"}, "transform": {"translate": [0, 1e16, 0]}}]})"),
            "s.json: objects[0].transform.translate: " + range);
  for (const char* scale : {"[1e-16, 1, 1]", "[1, -1e16, 1]"})
    EXPECT_EQ(
        error(std::string(R"({"objects": [{"surface": {"name": "sphere"}, "transform": {"scale": )") + scale + "}}]}"),
        "s.json: objects[0].transform.scale: each component's size must lie in [1e-15, 1e15] (GL lights in "
        "float): for a mesh in other units, fit it to the unit sphere (fit_to_unit_sphere)")
        << scale;
  EXPECT_NO_THROW(parse_scene(R"({"camera": {"eye": [0, 0, 1e15], "near": 1e14, "far": 2e15},
                                  "lights": [{"position": [-1e15, 0, 1e-300, 1], "spot_direction": [1e-300, 0, 0]}],
                                  "objects": [{"surface": {"name": "sphere"},
                                               "transform": {"scale": [1e15, -1e-15, 1]}}]})",
                              "s.json", "."));
  // What a mesh brings is checked where it is drawn: in the scene's units, or fitted.
  Scene far_sphere;
  far_sphere.objects.push_back({});
  far_sphere.objects[0].source.surface = "sphere";
  far_sphere.objects[0].source.parameters = {{"r", 1e16}};
  EXPECT_EQ(testing::error_message([&] { prepare_objects(far_sphere, make_plan(far_sphere)); }),
            "the surface sphere: drawn in the scene's units it reaches 1e+16, beyond the 1e+-15 GL's float lighting "
            "can square: scale it in its transform, or fit it to the unit sphere (fit_to_unit_sphere)");
  far_sphere.objects[0].fit_to_unit_sphere = true;
  EXPECT_EQ(prepare_objects(far_sphere, make_plan(far_sphere)).size(), 1u);

  // Defaults follow GL: light 0 white, light 1 dark, global ambient 0.2.
  const Scene s = parse_scene(R"({"lights": [{}, {}]})", "s.json", ".");
  EXPECT_EQ(s.lights[0].diffuse, (Rgba{1, 1, 1, 1}));
  EXPECT_EQ(s.lights[1].diffuse, (Rgba{0, 0, 0, 1}));
  EXPECT_EQ(s.global_ambient, (Rgba{0.2, 0.2, 0.2, 1}));
}

TEST(Shading, TheAnnotatedExampleSceneLoadsAndRenders) {
  const Scene scene = load_scene(NORMALS_DATA_DIR "/scenes/example.json");
  const EffectPlan plan = make_plan(scene);
  const Image image = render(scene, plan, prepare_objects(scene, plan), RenderPath::shader);
  EXPECT_EQ(image.width, scene.camera.width);
  EXPECT_GT(compare_images(image, make_image(image.width, image.height), 0).pixels_over, 1000u);
}

// A file seen from the front by the colour views, filling the frame.
Scene view_scene(const std::string& path, ColorMode color, int pixels = 256) {
  Scene scene = notes_example_scene();
  scene.camera.width = scene.camera.height = pixels;
  SceneObject object;
  object.source.mesh_path = path;
  object.fit_to_unit_sphere = true;
  scene.objects = {object};
  look_from(scene, *parse_view("20,25"));
  scene.color = color;
  return scene;
}

// Where a point of an object lands in the image: clip = P V M p, then the viewport (row 0 at the top).
std::array<int, 2> pixel_of(const Scene& scene, const DrawableObject& object, Vec3f point) {
  const Matrix4 clip = multiply(projection_matrix(scene.camera), multiply(view_matrix(scene.camera), object.model));
  const Vec3d p{point.x, point.y, point.z};
  const Vec3d c = transform_point(clip, p);
  const double w = clip[3] * p.x + clip[7] * p.y + clip[11] * p.z + clip[15];
  return {static_cast<int>(std::floor((c.x / w + 1) / 2 * scene.camera.width)),
          static_cast<int>(std::floor((1 - c.y / w) / 2 * scene.camera.height))};
}

bool near_colour(const std::uint8_t* pixel, const std::array<float, 4>& colour, int tolerance = 3) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(int{pixel[k]} - int{to_byte(colour[static_cast<std::size_t>(k)])}) > tolerance) return false;
  return true;
}

// The status view marks each hard case's vertices that are not ok where they are, in their status's colour.
TEST(Views, StatusMarksTheHardCasesVerticesWhereTheyAre) {
  const struct {
    const char* file;
    NormalStatus status;
    std::size_t count;
  } cases[] = {{"polygon_repeats_vertex.obj", NormalStatus::fallback, 1},
               {"knife_edge_two_sided_triangle.obj", NormalStatus::undefined, 3},
               {"isolated_vertices_octahedron2.obj", NormalStatus::isolated, 2}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = std::string(NORMALS_DATA_DIR) + "/hard/" + c.file;
    const Scene scene = view_scene(path, ColorMode::status);
    const EffectPlan plan = make_plan(scene);
    NormalsComputed counts;
    const auto objects = prepare_objects(scene, plan, &counts);
    EXPECT_EQ(c.status == NormalStatus::fallback    ? counts.fallback_vertices
              : c.status == NormalStatus::undefined ? counts.undefined_vertices
                                                    : counts.isolated_vertices,
              c.count);
    // The marks are the library's statuses, at those vertices' positions.
    io::NormalsRequest request;
    request.details = true;
    const io::MeshFile file = io::read_mesh_file(path);
    const io::FileNormals normals = io::compute_file_normals(file, request);
    // Drawn in the unit sphere about the bounding box's centre (view scenes fit the mesh to it).
    const std::vector<Vec3d>& positions = file.mesh().positions;
    Vec3d low = positions[0], high = low;
    for (const Vec3d& p : positions)
      for (int i = 0; i < 3; ++i) {
        low[i] = std::min(low[i], p[i]);
        high[i] = std::max(high[i], p[i]);
      }
    const Vec3d centre = 0.5 * low + 0.5 * high;
    double radius = 0;
    for (const Vec3d& p : positions) radius = std::max(radius, length(p - centre));
    std::vector<Vec3f> expected;
    for (std::size_t v = 0; v < file.mesh().vertex_count(); ++v)
      if (normals.details.vertex_status[v] == c.status) {
        const Vec3d p = positions[v] - centre;
        expected.push_back(
            {static_cast<float>(p.x / radius), static_cast<float>(p.y / radius), static_cast<float>(p.z / radius)});
      }
    ASSERT_EQ(expected.size(), c.count);
    const Image image = render(scene, plan, objects, RenderPath::fixed_function);
    for (const Vec3f& point : expected) {
      const auto it = std::find(objects[0].mark_points.begin(), objects[0].mark_points.end(), point);
      ASSERT_NE(it, objects[0].mark_points.end());
      EXPECT_EQ(objects[0].mark_colors[it - objects[0].mark_points.begin()], status_color(c.status));
      const auto [x, y] = pixel_of(scene, objects[0], point);
      ASSERT_TRUE(x >= 0 && y >= 0 && x < scene.camera.width && y < scene.camera.height);
      EXPECT_TRUE(near_colour(image.pixel(x, y), status_color(c.status)))
          << x << " " << y << ": " << int{image.pixel(x, y)[0]} << " " << int{image.pixel(x, y)[1]} << " "
          << int{image.pixel(x, y)[2]};
    }
  }
  // A zero-area triangle is outlined and marked as a degenerate face.
  const Scene scene = view_scene(NORMALS_DATA_DIR "/hard/zero_area_triangle_fan6_lift0.5.obj", ColorMode::status);
  NormalsComputed counts;
  const auto objects = prepare_objects(scene, make_plan(scene), &counts);
  EXPECT_EQ(counts.degenerate_faces, 1u);
  EXPECT_EQ(counts.undefined_vertices, 1u);
  EXPECT_EQ(objects[0].line_points.size(), 6u);  // its three edges
}

// Edge lines: the cube's twelve edges at crease 30, none at 180, in the sharp colour on the image.
// A mesh fitted to the frame draws the same image at any size: the fit is applied in double before GL's float
// pipeline (as a model matrix, a sphere of radius 1e20 or 1e-20 came out black: Mesa's eye normals of 1e20
// squared past float's range; at 1e-308 the scale itself was infinite).
TEST(Views, AMeshOfAnySizeFillsTheFrameTheSame) {
  const auto image_at = [](double radius) {
    const PolygonMesh sphere = testing::make_icosphere(2, radius);
    const std::string path =
        (std::filesystem::temp_directory_path() / ("normals_size_" + std::to_string(std::ilogb(radius)) + ".ply"))
            .string();
    io::write_mesh_file(path, io::make_mesh_file(sphere, io::FileFormat::ply), io::FileFormat::ply, {}, {});
    const Scene scene = view_scene(path, ColorMode::lit, 128);
    const EffectPlan plan = make_plan(scene);
    Image image = render(scene, plan, prepare_objects(scene, plan), RenderPath::fixed_function);
    std::filesystem::remove(path);
    return image;
  };
  const Image unit = image_at(1);
  EXPECT_GT(compare_images(unit, make_image(unit.width, unit.height), 8).pixels_over, 5000u);  // lit, not blank
  for (const double radius : {1e-308, 1e-20, 1e20, 1e300}) {
    EXPECT_EQ(compare_images(image_at(radius), unit, 1).pixels_over, 0u) << radius;
  }
}

TEST(Views, SharpEdgesAreDrawnAsLinesOverTheShading) {
  Scene scene = view_scene(NORMALS_DATA_DIR "/meshes/cube.obj", ColorMode::lit);
  scene.edges.sharp = scene.edges.boundary = true;
  scene.normals.crease_degrees = 30;
  const EffectPlan plan = make_plan(scene);
  NormalsComputed counts;
  const auto objects = prepare_objects(scene, plan, &counts);
  EXPECT_EQ(counts.sharp_lines, 12u);
  EXPECT_EQ(counts.boundary_lines, 0u);
  ASSERT_EQ(objects[0].line_points.size(), 24u);
  const auto sharp_pixels = [&](const Image& image) {
    std::size_t n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) n += near_colour(image.pixel(x, y), edge_color(EdgeKind::crease), 8);
    return n;
  };
  // The nine edges in sight, each over 100 pixels long: more than 600 pixels in that colour.
  EXPECT_GT(sharp_pixels(render(scene, plan, objects, RenderPath::fixed_function)), 600u);
  EXPECT_GT(sharp_pixels(render(scene, plan, objects, RenderPath::shader)), 600u);
  scene.normals.crease_degrees = 180;
  scene.normals.smoothing_groups = false;  // its `s 1` and `s 2` would keep eight edges sharp
  const auto smooth = prepare_objects(scene, plan, &counts);
  EXPECT_EQ(counts.sharp_lines, 0u);
  EXPECT_EQ(sharp_pixels(render(scene, plan, smooth, RenderPath::fixed_function)), 0u);
}

// The error view: a method against itself is zero everywhere; against another, the largest angle sets the
// scale; a file with no normals of its own has none to compare with.
TEST(Views, ErrorAgainstAMethodOrTheFilesOwnNormals) {
  Scene scene = view_scene("", ColorMode::error);
  scene.objects[0].source.surface = "ellipsoid";
  scene.objects[0].source.tessellation = "irregular";
  scene.objects[0].source.resolution = 16;
  scene.error_reference.method = Weighting::angle;
  NormalsComputed counts;
  const auto same = prepare_objects(scene, make_plan(scene), &counts);
  EXPECT_EQ(counts.largest_error_degrees, 0.0);
  for (const auto& colour : same[0].colors) EXPECT_EQ(colour, same[0].colors[0]);
  // Uniform weighting on an irregular mesh leans towards wherever the triangles crowd.
  scene.error_reference.method = Weighting::uniform;
  prepare_objects(scene, make_plan(scene), &counts);
  EXPECT_GT(counts.largest_error_degrees, 1.0);
  EXPECT_EQ(counts.error_scale_degrees, counts.largest_error_degrees);
  scene.error_reference.scale_degrees = 90;
  prepare_objects(scene, make_plan(scene), &counts);
  EXPECT_EQ(counts.error_scale_degrees, 90.0);
  scene.error_reference.method.reset();
  EXPECT_THROW(prepare_objects(scene, make_plan(scene), &counts), std::invalid_argument);
}

// The confidence view: each corner coloured by its vertex's estimated error (normal_errors.h), the largest
// setting the scale; the estimate of the method the request names, not of the file's own normals.
TEST(Views, ConfidenceShowsEachVertexsEstimatedError) {
  Scene scene = view_scene("", ColorMode::confidence);
  scene.objects[0].source.surface = "ellipsoid";
  scene.objects[0].source.tessellation = "irregular";
  scene.objects[0].source.resolution = 64;  // fine enough for a model of every vertex's three-ring
  NormalsComputed counts;
  const auto angle = prepare_objects(scene, make_plan(scene), &counts);
  const double angle_largest = counts.largest_error_degrees;
  EXPECT_GT(angle_largest, 0.5);
  EXPECT_EQ(counts.error_scale_degrees, angle_largest);
  std::set<std::array<float, 4>> colours(angle[0].colors.begin(), angle[0].colors.end());
  EXPECT_GT(colours.size(), 10u);
  // The jet's estimates on the same mesh are smaller: its largest below half of angle's.
  scene.normals.method = Weighting::jet;
  prepare_objects(scene, make_plan(scene), &counts);
  EXPECT_LT(counts.largest_error_degrees, 0.5 * angle_largest);
}

TEST(Demo, SilhouetteDeviationIsTheSagittaAndInteriorErrorFallsFromFlatToPhong) {
  SphereDemoOptions options;  // 1024 pixels, N = 8, 16, 32
  const SphereDemo demo = run_sphere_demo(options);
  ASSERT_EQ(demo.measurements.size(), 9u);
  for (std::size_t r = 0; r < 3; ++r) {
    const SphereMeasurement& flat = demo.measurements[3 * r];
    const SphereMeasurement& gouraud = demo.measurements[3 * r + 1];
    const SphereMeasurement& phong = demo.measurements[3 * r + 2];
    // Measured (pixel centres, both renderers) against r (1 - cos(pi / N)) with the perspective's share: 35.3,
    // 9.1 and 2.5 pixels, within a pixel.
    for (const SphereMeasurement* m : {&flat, &gouraud, &phong})
      EXPECT_NEAR(m->silhouette_deviation, m->predicted_deviation, 1.0) << m->resolution << " " << m->mode;
    EXPECT_NEAR(flat.plain_sagitta, 1024 * 0.45 * (1 - std::cos(std::numbers::pi / flat.resolution)), 0.5);
    EXPECT_GT(flat.interior_mean, gouraud.interior_mean) << flat.resolution;
    EXPECT_GT(gouraud.interior_mean, phong.interior_mean) << flat.resolution;
  }
  // Finer tessellations: smaller silhouette error (about 4x per doubling, as the sagitta).
  EXPECT_GT(demo.measurements[0].silhouette_deviation, 3 * demo.measurements[3].silhouette_deviation);
  EXPECT_GT(demo.measurements[3].silhouette_deviation, 3 * demo.measurements[6].silhouette_deviation);
}

TEST(Demo, ExactSphereMatchesAFineTessellationLitPerPixel) {
  // The ray-cast sphere and a 256-segment sphere under per-pixel phong shading differ only at the rim and by
  // the interpolated normal: a few levels.
  Scene scene = sphere_demo_scene(256);
  scene.shading = ShadingMode::phong;
  scene.objects[0].source.resolution = 256;
  const EffectPlan plan = make_plan(scene);
  const Image mesh = render(scene, plan, prepare_objects(scene, plan), RenderPath::shader);
  const ExactImage exact = render_exact_ellipsoid(scene, {{1, 1, 1}, identity_matrix(), scene.objects[0].front});
  const std::vector<std::uint8_t> coverage = coverage_of(mesh, scene.background);
  std::size_t both = 0, over = 0;
  for (std::size_t i = 0; i < coverage.size(); ++i) {
    if (!coverage[i] || !exact.coverage[i]) continue;
    ++both;
    for (int c = 0; c < 3; ++c) over += std::abs(int{mesh.rgba[4 * i + c]} - int{exact.image.rgba[4 * i + c]}) > 3;
  }
  EXPECT_GT(both, 30000u);
  EXPECT_LT(over, both / 200);
}

TEST(Demo, SphereTracingTheImplicitSphereMatchesTheRayCastOne) {
  // The same unit sphere, once as an ellipsoid (closed-form intersection, exact normal), once as the implicit
  // distance (sphere tracing, dual-number normal): the same coverage and colours to within a level.
  const Scene scene = sphere_demo_scene(128);
  const ExactImage cast = render_exact_ellipsoid(scene, {{1, 1, 1}, identity_matrix(), scene.objects[0].front});
  const ExactImage traced =
      render_exact_implicit(scene, implicit::make_implicit_shape("sphere"), identity_matrix(), scene.objects[0].front);
  // Grazing rays at the rim march slowly and may stop short of a tangent hit: a few pixels of the ~400 on the
  // outline (measured 16). Where both cover, the colours agree to a level.
  std::size_t differ = 0, both = 0, over = 0;
  for (std::size_t i = 0; i < cast.coverage.size(); ++i) {
    differ += cast.coverage[i] != traced.coverage[i];
    if (!cast.coverage[i] || !traced.coverage[i]) continue;
    ++both;
    for (int c = 0; c < 3; ++c)
      over += std::abs(int{cast.image.rgba[4 * i + c]} - int{traced.image.rgba[4 * i + c]}) > 1;
  }
  EXPECT_LT(differ, 40u);
  EXPECT_GT(both, 10000u);
  EXPECT_EQ(over, 0u);
  // A torus, traced, covers what its analytic outline predicts at the centre: the hole is background.
  Transform t;
  t.rotate_axis = {1, 0, 0};
  t.rotate_degrees = 0;
  const ExactImage torus =
      render_exact_implicit(scene, implicit::make_implicit_shape("torus"), t.matrix(), scene.objects[0].front);
  EXPECT_EQ(torus.coverage[64 * 128 + 64], 0);
  EXPECT_EQ(torus.coverage[64 * 128 + 64 + 40], 1);  // on the ring, 0.75 units right of the centre
}

}  // namespace
}  // namespace normals::shading

// Writes the hard-case corpus of data/hard/: one OBJ per case, the generator's parameters in the file name,
// coordinates with 17 significant digits (every double round-trips). Run by hand after changing a case:
//   build/bin/make_hard_cases data/hard
// data/hard/README.md says what each case is and what every method must return.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string>
#include <vector>

namespace {

struct Case {
  std::vector<std::array<double, 3>> v;
  std::vector<std::vector<int>> f;
};

void write(const std::string& directory, const std::string& name, const Case& c) {
  const std::string path = directory + "/" + name + ".obj";
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (!out) {
    std::perror(path.c_str());
    std::exit(1);
  }
  std::fprintf(out, "# hard case %s, written by tests/hard/make_hard_cases.cpp\n", name.c_str());
  for (const auto& p : c.v) std::fprintf(out, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
  for (const auto& face : c.f) {
    std::fprintf(out, "f");
    for (const int i : face) std::fprintf(out, " %d", i + 1);
    std::fprintf(out, "\n");
  }
  std::fclose(out);
}

// An octahedron: six vertices on the axes, eight faces; every vertex normal is its axis.
Case octahedron(double scale, double offset) {
  Case c;
  for (int axis = 0; axis < 3; ++axis)
    for (const double s : {1.0, -1.0}) {
      std::array<double, 3> p{offset, offset, offset};
      p[static_cast<std::size_t>(axis)] += s * scale;
      c.v.push_back(p);
    }
  // +x 0, -x 1, +y 2, -y 3, +z 4, -z 5; faces counter-clockwise seen from outside.
  c.f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return c;
}

// A fan of n triangles around vertex 0 at the origin on the plane z = 0 lifted into a shallow cone of height
// `lift`: the centre's normal is +z.
Case fan(int n, double lift) {
  Case c;
  c.v.push_back({0, 0, lift});
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    c.v.push_back({std::cos(a), std::sin(a), 0});
  }
  for (int i = 0; i < n; ++i) c.f.push_back({0, 1 + i, 1 + (i + 1) % n});
  return c;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "data/hard";
  {  // A fan whose one triangle is collinear (zero area): it must contribute nothing.
    Case c = fan(6, 0.5);
    c.v.push_back({0.5, 0, 0.25});  // on the segment from the centre to vertex 1
    c.f.push_back({0, 1, 7});
    write(dir, "zero_area_triangle_fan6_lift0.5", c);
  }
  {  // Two distinct vertices at one position, one triangle between them: degenerate, contributes nothing.
    Case c = fan(5, 0.3);
    c.v.push_back({1, 0, 0});  // a copy of vertex 1
    c.f.push_back({0, 6, 1});
    write(dir, "coincident_vertices_fan5_lift0.3", c);
  }
  for (const double angle : {1e-6, 1e-9, 1e-12}) {  // needles: one corner of `angle` radians
    Case c = octahedron(1, 0);
    const int a = static_cast<int>(c.v.size());
    c.v.push_back({0, 0, 3});
    c.v.push_back({1, 0, 3});
    c.v.push_back({std::cos(angle), std::sin(angle), 3});
    c.f.push_back({a, a + 1, a + 2});
    char name[64];
    std::snprintf(name, sizeof name, "needle_angle%g", angle);
    write(dir, name, c);
  }
  for (const double gap : {1e-6, 1e-9, 1e-12}) {  // caps: one corner of pi - gap radians
    Case c;
    c.v = {{-1, 0, 0}, {1, 0, 0}, {0, std::tan(gap / 2), 0}, {0, -1, 0.2}};
    c.f = {{0, 1, 2}, {1, 0, 3}};
    char name[64];
    std::snprintf(name, sizeof name, "cap_angle_pi-%g", gap);
    write(dir, name, c);
  }
  for (const double lift : {1e-8, 1e-12}) {  // nearly flat fans: tiny tilts must not flip or blow up
    char name[64];
    std::snprintf(name, sizeof name, "near_flat_fan8_lift%g", lift);
    write(dir, name, fan(8, lift));
  }
  write(dir, "translated_octahedron_offset1e8", octahedron(1, 1e8));
  for (const double scale : {1e-150, 1e150, 1e-30, 1e30}) {  // the last two are the float cases
    char name[64];
    std::snprintf(name, sizeof name, "scaled_octahedron_scale%g", scale);
    write(dir, name, octahedron(scale, 0));
  }
  {  // Three triangles on one edge (a non-manifold "book").
    Case c;
    c.v = {{0, 0, 0}, {0, 0, 1}, {1, 0, 0}, {-0.5, 0.8, 0}, {-0.5, -0.8, 0}};
    c.f = {{0, 1, 2}, {0, 1, 3}, {1, 0, 4}};
    write(dir, "nonmanifold_edge_book3", c);
  }
  {  // Two tetrahedra touching at one vertex (a bow tie).
    Case c;
    c.v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1}, {-1, 0, 0}, {0, -1, 0}, {-0.3, -0.3, -1}};
    c.f = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}, {0, 4, 5}, {0, 6, 4}, {4, 6, 5}, {5, 6, 0}};
    write(dir, "nonmanifold_vertex_bowtie", c);
  }
  {  // A strip of four quads, the third wound the other way.
    Case c;
    for (int i = 0; i <= 4; ++i) {
      c.v.push_back({static_cast<double>(i), 0, 0.1 * i * i});
      c.v.push_back({static_cast<double>(i), 1, 0.1 * i * i});
    }
    for (int i = 0; i < 4; ++i) {
      const int a = 2 * i;
      if (i == 2)
        c.f.push_back({a, a + 1, a + 3, a + 2});
      else
        c.f.push_back({a, a + 2, a + 3, a + 1});
    }
    write(dir, "inconsistent_orientation_strip4", c);
  }
  {  // An octahedron with two vertices no face uses.
    Case c = octahedron(1, 0);
    c.v.push_back({5, 5, 5});
    c.v.push_back({-5, 0, 0});
    write(dir, "isolated_vertices_octahedron2", c);
  }
  {  // An octahedron with one face listed twice.
    Case c = octahedron(1, 0);
    c.f.push_back(c.f[0]);
    write(dir, "duplicate_face_octahedron", c);
  }
  {  // Polygons: a pentagon repeating a vertex, a collinear quad, a concave L, a strongly non-planar quad.
    Case c;
    c.v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 1.5, 0}};
    c.f = {{0, 1, 2, 4, 2, 3}};
    write(dir, "polygon_repeats_vertex", c);
    c.v = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    c.f = {{0, 1, 2, 3}};
    write(dir, "polygon_collinear_quad", c);
    c.v = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
    c.f = {{0, 1, 2, 3, 4, 5}};
    write(dir, "polygon_concave_L", c);
    c.v = {{0, 0, 0}, {1, 0, 1}, {1, 1, 0}, {0, 1, 1}};
    c.f = {{0, 1, 2, 3}};
    write(dir, "polygon_nonplanar_saddle", c);
  }
  {  // A knife edge: two triangles on the same three vertices, wound against each other: normals cancel.
    Case c;
    c.v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    c.f = {{0, 1, 2}, {0, 2, 1}};
    write(dir, "knife_edge_two_sided_triangle", c);
  }
  return 0;
}

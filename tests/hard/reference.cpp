#include "reference.h"

#include <mpfr.h>

#include <cmath>
#include <stdexcept>

namespace normals::testing {
namespace {

constexpr mpfr_prec_t bits = 8192;

// An MPFR number with value semantics, just enough arithmetic for the references.
class Big {
 public:
  Big(double x = 0) {
    mpfr_init2(v_, bits);
    mpfr_set_d(v_, x, MPFR_RNDN);
  }
  Big(const Big& o) {
    mpfr_init2(v_, bits);
    mpfr_set(v_, o.v_, MPFR_RNDN);
  }
  Big& operator=(const Big& o) {
    mpfr_set(v_, o.v_, MPFR_RNDN);
    return *this;
  }
  ~Big() { mpfr_clear(v_); }
  friend Big operator+(const Big& a, const Big& b) { return op(mpfr_add, a, b); }
  friend Big operator-(const Big& a, const Big& b) { return op(mpfr_sub, a, b); }
  friend Big operator*(const Big& a, const Big& b) { return op(mpfr_mul, a, b); }
  friend Big operator/(const Big& a, const Big& b) { return op(mpfr_div, a, b); }
  friend Big sqrt(const Big& a) {
    Big r;
    mpfr_sqrt(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  friend Big atan2(const Big& y, const Big& x) { return op(mpfr_atan2, y, x); }
  friend Big abs(const Big& a) {
    Big r;
    mpfr_abs(r.v_, a.v_, MPFR_RNDN);
    return r;
  }
  int sign() const { return mpfr_sgn(v_); }
  double to_double() const { return mpfr_get_d(v_, MPFR_RNDN); }
  static Big pi() {
    Big r;
    mpfr_const_pi(r.v_, MPFR_RNDN);
    return r;
  }

 private:
  template <class F>
  static Big op(F f, const Big& a, const Big& b) {
    Big r;
    f(r.v_, a.v_, b.v_, MPFR_RNDN);
    return r;
  }
  mpfr_t v_;
};

struct BigVec {
  Big x, y, z;
};
BigVec sub(const BigVec& a, const BigVec& b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
BigVec add(const BigVec& a, const BigVec& b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
BigVec scale(const Big& s, const BigVec& a) {
  return {s * a.x, s * a.y, s * a.z};
}
BigVec crossb(const BigVec& a, const BigVec& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Big dotb(const BigVec& a, const BigVec& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
Big norm(const BigVec& a) {
  return sqrt(dotb(a, a));
}
BigVec big(Vec3d p) {
  return {Big(p.x), Big(p.y), Big(p.z)};
}
Vec3d unit_double(const BigVec& a) {
  const Big l = norm(a);
  if (l.sign() == 0) return {};
  return {(a.x / l).to_double(), (a.y / l).to_double(), (a.z / l).to_double()};
}

}  // namespace

int weighting_slot(Weighting weighting) {
  switch (weighting) {
    case Weighting::uniform: return 0;
    case Weighting::area: return 1;
    case Weighting::angle: return 2;
    case Weighting::max: return 3;
    default: throw std::invalid_argument("no reference for this weighting");
  }
}

ExactReference exact_reference(const PolygonMesh& mesh) {
  ExactReference r;
  const std::size_t faces = mesh.face_count();
  std::vector<BigVec> unit(faces, BigVec{});
  std::vector<bool> degenerate(faces, true);
  std::vector<Big> area(faces);
  for (std::size_t f = 0; f < faces; ++f) {
    const Index first = mesh.face_offsets[f], size = mesh.face_offsets[f + 1] - first;
    BigVec sum{};
    if (size >= 3) {
      const BigVec p0 = big(mesh.positions[mesh.face_indices[first]]);
      for (Index k = 1; k + 1 < size; ++k)
        sum = add(sum, crossb(sub(big(mesh.positions[mesh.face_indices[first + k]]), p0),
                              sub(big(mesh.positions[mesh.face_indices[first + k + 1]]), p0)));
    }
    const Big l = norm(sum);
    degenerate[f] = l.sign() == 0;
    area[f] = l / Big(2);
    if (!degenerate[f]) unit[f] = scale(Big(1) / l, sum);
    r.face_normals.push_back(unit_double(sum));
    r.face_areas.push_back(area[f].to_double());
  }

  const Big two_pi = Big::pi() * Big(2);
  std::vector<Big> angle(mesh.corner_count()), max_weight(mesh.corner_count());
  for (std::size_t f = 0; f < faces; ++f) {
    const Index first = mesh.face_offsets[f], size = mesh.face_offsets[f + 1] - first;
    for (Index k = 0; k < size; ++k) {
      const Index c = first + k;
      if (degenerate[f]) continue;
      const BigVec p = big(mesh.positions[mesh.face_indices[c]]);
      const BigVec e1 = sub(big(mesh.positions[mesh.face_indices[first + (k + 1) % size]]), p);
      const BigVec e2 = sub(big(mesh.positions[mesh.face_indices[first + (k + size - 1) % size]]), p);
      const BigVec cr = crossb(e1, e2);
      Big sine, cosine;
      if (size == 3) {
        sine = norm(cr);
        cosine = dotb(e1, e2);
      } else {
        sine = dotb(cr, unit[f]);
        cosine = dotb(e1, e2) - dotb(e1, unit[f]) * dotb(e2, unit[f]);
      }
      Big a = atan2(sine, cosine);
      if (a.sign() < 0) a = a + two_pi;
      angle[c] = a;
      const Big denominator = dotb(e1, e1) * dotb(e2, e2);
      max_weight[c] = denominator.sign() > 0 ? abs(sine) / denominator : Big(0);
    }
  }
  for (std::size_t c = 0; c < mesh.corner_count(); ++c) {
    r.corner_angles.push_back(angle[c].to_double());
    r.corner_max_weights.push_back(max_weight[c].to_double());
  }

  r.vertex_normals.assign(mesh.vertex_count(), {});
  r.vertex_sum_ratios.assign(mesh.vertex_count(), {});
  std::vector<std::array<BigVec, 4>> sums(mesh.vertex_count());
  std::vector<std::array<Big, 4>> magnitudes(mesh.vertex_count());
  for (std::size_t f = 0; f < faces; ++f) {
    if (degenerate[f]) continue;
    for (Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const Index v = mesh.face_indices[c];
      const Big weights[4] = {Big(1), area[f], angle[c], max_weight[c]};
      for (int w = 0; w < 4; ++w) {
        sums[v][w] = add(sums[v][w], scale(weights[w], unit[f]));
        magnitudes[v][w] = magnitudes[v][w] + abs(weights[w]);
      }
    }
  }
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (int w = 0; w < 4; ++w) {
      r.vertex_normals[v][w] = unit_double(sums[v][w]);
      r.vertex_sum_ratios[v][w] = magnitudes[v][w].sign() > 0 ? (norm(sums[v][w]) / magnitudes[v][w]).to_double() : 0.0;
    }
  return r;
}

}  // namespace normals::testing

#include "normals/implicit/implicit_shape.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace normals::implicit {
namespace {

template <class T>
T length3(Vec3<T> p) {
  return sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
}

template <class T>
T clamp(T x, T low, T high) {
  return min(max(x, low), high);
}

template <class T>
T evaluate_node(const ImplicitNode& n, Vec3<T> p) {
  using S = decltype(value_of(T{}));
  const auto k = [&](std::size_t i) { return T(static_cast<S>(n.parameters[i])); };
  const T zero(S(0));
  switch (n.kind) {
    case NodeKind::sphere: return length3(p) - k(0);
    case NodeKind::box:
    case NodeKind::rounded_box: {
      const T r = n.kind == NodeKind::rounded_box ? k(3) : zero;
      const Vec3<T> q{abs(p.x) - (k(0) - r), abs(p.y) - (k(1) - r), abs(p.z) - (k(2) - r)};
      const Vec3<T> outside{max(q.x, zero), max(q.y, zero), max(q.z, zero)};
      return length3(outside) + min(max(q.x, max(q.y, q.z)), zero) - r;
    }
    case NodeKind::torus: {
      const T qx = sqrt(p.x * p.x + p.y * p.y) - k(0);
      return sqrt(qx * qx + p.z * p.z) - k(1);
    }
    case NodeKind::capsule: {
      const T half = k(1) * T(S(0.5));
      const T dz = p.z - clamp(p.z, -half, half);
      return length3(Vec3<T>{p.x, p.y, dz}) - k(0);
    }
    case NodeKind::cylinder: {
      const T dx = sqrt(p.x * p.x + p.y * p.y) - k(0);
      const T dz = abs(p.z) - k(1) * T(S(0.5));
      const T ox = max(dx, zero), oz = max(dz, zero);
      return min(max(dx, dz), zero) + sqrt(ox * ox + oz * oz);
    }
    case NodeKind::plane: return k(0) * p.x + k(1) * p.y + k(2) * p.z + k(3);
    case NodeKind::tanglecube: {
      const Vec3<T> q = T(S(1)) / k(0) * p;
      const auto quartic = [](T x) { return x * x * x * x - T(S(5)) * x * x; };
      return quartic(q.x) + quartic(q.y) + quartic(q.z) + T(S(11.8));
    }
    case NodeKind::blobby: {
      T sum = zero;
      for (std::size_t i = 2; i + 2 < n.parameters.size(); i += 3) {
        const Vec3<T> d{p.x - k(i), p.y - k(i + 1), p.z - k(i + 2)};
        sum = sum + exp(-k(1) * (d.x * d.x + d.y * d.y + d.z * d.z));
      }
      return k(0) - sum;
    }
    case NodeKind::double_cone: {
      const T t(static_cast<S>(std::tan(n.parameters[0] * std::numbers::pi / 180)));
      return p.x * p.x + p.y * p.y - t * t * p.z * p.z;
    }
    case NodeKind::unite:
    case NodeKind::intersect: {
      T v = evaluate_node(n.children[0], p);
      for (std::size_t i = 1; i < n.children.size(); ++i)
        v = n.kind == NodeKind::unite ? min(v, evaluate_node(n.children[i], p))
                                      : max(v, evaluate_node(n.children[i], p));
      return v;
    }
    case NodeKind::subtract: return max(evaluate_node(n.children[0], p), -evaluate_node(n.children[1], p));
    case NodeKind::smooth_unite:
    case NodeKind::smooth_intersect:
    case NodeKind::smooth_subtract: {
      const T a = evaluate_node(n.children[0], p);
      T b = evaluate_node(n.children[1], p);
      const T half(S(0.5)), one(S(1));
      T h;
      if (n.kind == NodeKind::smooth_unite) {
        h = clamp(half + half * (b - a) / k(0), zero, one);
        return b * (one - h) + a * h - k(0) * h * (one - h);
      }
      if (n.kind == NodeKind::smooth_intersect) {
        h = clamp(half - half * (b - a) / k(0), zero, one);
        return b * (one - h) + a * h + k(0) * h * (one - h);
      }
      h = clamp(half - half * (b + a) / k(0), zero, one);
      return a * (one - h) - b * h + k(0) * h * (one - h);
    }
    case NodeKind::transform: {
      // local = S^-1 R^T (p - t); f = child(local) * min(S): a uniform scale keeps distances distances.
      const Vec3<T> d{p.x - k(0), p.y - k(1), p.z - k(2)};
      const auto column = [&](int c) { return Vec3<T>{k(3 + 3 * c), k(4 + 3 * c), k(5 + 3 * c)}; };
      const Vec3<T> local{dot(column(0), d) / k(12), dot(column(1), d) / k(13), dot(column(2), d) / k(14)};
      const S smallest = static_cast<S>(std::min({n.parameters[12], n.parameters[13], n.parameters[14]}));
      return evaluate_node(n.children[0], local) * T(smallest);
    }
  }
  return zero;
}

using ValueGradient = ImplicitShape::ValueGradient;

Vec3d unit_or_zero(Vec3d v, double l) {
  return l > 0 ? (1 / l) * v : Vec3d{};
}

ValueGradient analytic_node(const ImplicitNode& n, Vec3d p) {
  const auto& k = n.parameters;
  switch (n.kind) {
    case NodeKind::sphere: {
      const double l = length(p);
      return {l - k[0], unit_or_zero(p, l)};
    }
    case NodeKind::box:
    case NodeKind::rounded_box: {
      const double r = n.kind == NodeKind::rounded_box ? k[3] : 0;
      const Vec3d q{std::fabs(p.x) - (k[0] - r), std::fabs(p.y) - (k[1] - r), std::fabs(p.z) - (k[2] - r)};
      const Vec3d outside{std::max(q.x, 0.0), std::max(q.y, 0.0), std::max(q.z, 0.0)};
      const double l = length(outside);
      const Vec3d sign{std::copysign(1.0, p.x), std::copysign(1.0, p.y), std::copysign(1.0, p.z)};
      if (l > 0) {
        const Vec3d u = (1 / l) * outside;
        return {l - r, {u.x * sign.x, u.y * sign.y, u.z * sign.z}};
      }
      // Inside: the nearest face's normal.
      const int axis = q.x >= q.y && q.x >= q.z ? 0 : (q.y >= q.z ? 1 : 2);
      Vec3d g{};
      g[axis] = sign[axis];
      return {q[axis] - r, g};
    }
    case NodeKind::torus: {
      const double rho = std::hypot(p.x, p.y);
      const double qx = rho - k[0];
      const double d = std::hypot(qx, p.z);
      const Vec3d g = rho > 0 ? Vec3d{qx * p.x / rho, qx * p.y / rho, p.z} : Vec3d{0, 0, p.z};
      return {d - k[1], unit_or_zero(g, d)};
    }
    case NodeKind::capsule: {
      const double half = 0.5 * k[1];
      const Vec3d d{p.x, p.y, p.z - std::clamp(p.z, -half, half)};
      const double l = length(d);
      return {l - k[0], unit_or_zero(d, l)};
    }
    case NodeKind::cylinder: {
      const double rho = std::hypot(p.x, p.y);
      const double dx = rho - k[0], dz = std::fabs(p.z) - 0.5 * k[1];
      const Vec3d radial = rho > 0 ? Vec3d{p.x / rho, p.y / rho, 0} : Vec3d{};
      const Vec3d axial{0, 0, std::copysign(1.0, p.z)};
      if (dx > 0 && dz > 0) {
        const double l = std::hypot(dx, dz);
        return {l, (dx / l) * radial + (dz / l) * axial};
      }
      if (dx > 0 || dx >= dz) return {dx > 0 ? dx : std::max(dx, dz), radial};
      return {dz > 0 ? dz : std::max(dx, dz), axial};
    }
    case NodeKind::plane: return {k[0] * p.x + k[1] * p.y + k[2] * p.z + k[3], {k[0], k[1], k[2]}};
    case NodeKind::tanglecube: {
      const Vec3d q = (1 / k[0]) * p;
      const auto f = [](double x) { return x * x * x * x - 5 * x * x; };
      const auto df = [](double x) { return 4 * x * x * x - 10 * x; };
      return {f(q.x) + f(q.y) + f(q.z) + 11.8, (1 / k[0]) * Vec3d{df(q.x), df(q.y), df(q.z)}};
    }
    case NodeKind::blobby: {
      double sum = 0;
      Vec3d g{};
      for (std::size_t i = 2; i + 2 < k.size(); i += 3) {
        const Vec3d d{p.x - k[i], p.y - k[i + 1], p.z - k[i + 2]};
        const double e = std::exp(-k[1] * dot(d, d));
        sum += e;
        g += (2 * k[1] * e) * d;
      }
      return {k[0] - sum, g};
    }
    case NodeKind::double_cone: {
      const double t = std::tan(k[0] * std::numbers::pi / 180);
      return {p.x * p.x + p.y * p.y - t * t * p.z * p.z, {2 * p.x, 2 * p.y, -2 * t * t * p.z}};
    }
    case NodeKind::unite:
    case NodeKind::intersect: {
      ValueGradient v = analytic_node(n.children[0], p);
      for (std::size_t i = 1; i < n.children.size(); ++i) {
        const ValueGradient c = analytic_node(n.children[i], p);
        if (n.kind == NodeKind::unite ? c.value < v.value : c.value > v.value) v = c;
      }
      return v;
    }
    case NodeKind::subtract: {
      const ValueGradient a = analytic_node(n.children[0], p);
      const ValueGradient b = analytic_node(n.children[1], p);
      return -b.value > a.value ? ValueGradient{-b.value, -b.gradient} : a;
    }
    case NodeKind::smooth_unite:
    case NodeKind::smooth_intersect:
    case NodeKind::smooth_subtract: {
      // The blend's derivative: the terms in dh cancel (h is chosen so), leaving (1 - h) grad b + h grad a.
      const ValueGradient a = analytic_node(n.children[0], p);
      const ValueGradient b = analytic_node(n.children[1], p);
      const double r = k[0];
      if (n.kind == NodeKind::smooth_subtract) {
        const double h = std::clamp(0.5 - 0.5 * (b.value + a.value) / r, 0.0, 1.0);
        return {a.value * (1 - h) - b.value * h + r * h * (1 - h), (1 - h) * a.gradient - h * b.gradient};
      }
      const double sign = n.kind == NodeKind::smooth_unite ? 1 : -1;
      const double h = std::clamp(0.5 + sign * 0.5 * (b.value - a.value) / r, 0.0, 1.0);
      return {b.value * (1 - h) + a.value * h - sign * r * h * (1 - h), (1 - h) * b.gradient + h * a.gradient};
    }
    case NodeKind::transform: {
      const Vec3d d{p.x - k[0], p.y - k[1], p.z - k[2]};
      const Vec3d c0{k[3], k[4], k[5]}, c1{k[6], k[7], k[8]}, c2{k[9], k[10], k[11]};
      const Vec3d local{dot(c0, d) / k[12], dot(c1, d) / k[13], dot(c2, d) / k[14]};
      const ValueGradient child = analytic_node(n.children[0], local);
      const double smallest = std::min({k[12], k[13], k[14]});
      // d local / d p = S^-1 R^T, so grad = R S^-1 grad_child, times the outer factor.
      const Vec3d scaled{child.gradient.x / k[12], child.gradient.y / k[13], child.gradient.z / k[14]};
      return {child.value * smallest, smallest * (scaled.x * c0 + scaled.y * c1 + scaled.z * c2)};
    }
  }
  return {0, {}};
}

double crease_margin_node(const ImplicitNode& n, Vec3d p) {
  double margin = std::numeric_limits<double>::infinity();
  switch (n.kind) {
    case NodeKind::unite:
    case NodeKind::intersect:
    case NodeKind::subtract: {
      std::vector<double> values;
      for (const ImplicitNode& c : n.children) {
        values.push_back(analytic_node(c, p).value);
        margin = std::min(margin, crease_margin_node(c, p));
      }
      if (n.kind == NodeKind::subtract) values[1] = -values[1];
      // The two extreme children: a crease where the chosen one and the runner-up are equal.
      std::sort(values.begin(), values.end());
      const double gap =
          n.kind == NodeKind::unite ? values[1] - values[0] : values[values.size() - 1] - values[values.size() - 2];
      return std::min(margin, gap);
    }
    case NodeKind::smooth_unite:
    case NodeKind::smooth_intersect:
    case NodeKind::smooth_subtract:
      for (const ImplicitNode& c : n.children) margin = std::min(margin, crease_margin_node(c, p));
      return margin;
    case NodeKind::transform: {
      const auto& k = n.parameters;
      const Vec3d d{p.x - k[0], p.y - k[1], p.z - k[2]};
      const Vec3d local{dot(Vec3d{k[3], k[4], k[5]}, d) / k[12], dot(Vec3d{k[6], k[7], k[8]}, d) / k[13],
                        dot(Vec3d{k[9], k[10], k[11]}, d) / k[14]};
      return crease_margin_node(n.children[0], local) * std::min({k[12], k[13], k[14]});
    }
    default: return margin;
  }
}

struct Summary {
  bool distance;
  double feature;
  Bounds bounds;
  bool bounded = true;  // false: the surface reaches infinity (a plane, a cone), clipped only by `bounds`
};

Bounds box_bounds(Vec3d half) {
  return {-half, half};
}

Summary summarize(const ImplicitNode& n) {
  const auto& k = n.parameters;
  const auto expects = [&](std::size_t parameters, std::size_t children) {
    if (k.size() < parameters || n.children.size() < children)
      throw std::invalid_argument("implicit shape: a node lacks parameters or children");
  };
  switch (n.kind) {
    case NodeKind::sphere: expects(1, 0); return {true, k[0], box_bounds({k[0], k[0], k[0]})};
    case NodeKind::box: expects(3, 0); return {true, std::min({k[0], k[1], k[2]}), box_bounds({k[0], k[1], k[2]})};
    case NodeKind::rounded_box:
      expects(4, 0);
      return {true, std::min({k[0], k[1], k[2], k[3]}), box_bounds({k[0], k[1], k[2]})};
    case NodeKind::torus: expects(2, 0); return {true, k[1], box_bounds({k[0] + k[1], k[0] + k[1], k[1]})};
    case NodeKind::capsule: expects(2, 0); return {true, k[0], box_bounds({k[0], k[0], k[0] + 0.5 * k[1]})};
    case NodeKind::cylinder:
      expects(2, 0);
      return {true, std::min(k[0], 0.5 * k[1]), box_bounds({k[0], k[0], 0.5 * k[1]})};
    case NodeKind::plane: expects(4, 0); return {true, 1, box_bounds({1, 1, 1}), false};
    case NodeKind::tanglecube: expects(1, 0); return {false, k[0], box_bounds({2.8 * k[0], 2.8 * k[0], 2.8 * k[0]})};
    case NodeKind::blobby: {
      expects(5, 0);
      // Beyond this distance from every centre even all blobs together stay below the threshold.
      const double blobs = static_cast<double>((k.size() - 2) / 3);
      const double reach = std::sqrt(std::max(0.0, std::log(blobs / k[0])) / k[1]) + 0.1;
      Bounds b{{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}};
      for (std::size_t i = 2; i + 2 < k.size(); i += 3)
        for (int a = 0; a < 3; ++a) {
          b.low[a] = std::min(b.low[a], k[i + a] - reach);
          b.high[a] = std::max(b.high[a], k[i + a] + reach);
        }
      return {false, 1 / std::sqrt(k[1]), b};
    }
    case NodeKind::double_cone: expects(1, 0); return {false, 1, box_bounds({1, 1, 1}), false};
    case NodeKind::unite:
    case NodeKind::intersect:
    case NodeKind::subtract:
    case NodeKind::smooth_unite:
    case NodeKind::smooth_intersect:
    case NodeKind::smooth_subtract: {
      const bool smooth = n.kind == NodeKind::smooth_unite || n.kind == NodeKind::smooth_intersect ||
                          n.kind == NodeKind::smooth_subtract;
      expects(smooth ? 1 : 0, 2);
      Summary s = summarize(n.children[0]);
      for (std::size_t i = 1; i < n.children.size(); ++i) {
        const Summary c = summarize(n.children[i]);
        s.distance = s.distance && c.distance && !smooth;
        // A union is bounded when every part is, an intersection when any is, a difference when its first is.
        if (n.kind == NodeKind::unite || n.kind == NodeKind::smooth_unite)
          s.bounded = s.bounded && c.bounded;
        else if (n.kind == NodeKind::intersect || n.kind == NodeKind::smooth_intersect)
          s.bounded = s.bounded || c.bounded;
        s.feature = std::min(s.feature, c.feature);
        for (int a = 0; a < 3; ++a)
          if (n.kind == NodeKind::unite || n.kind == NodeKind::smooth_unite) {
            s.bounds.low[a] = std::min(s.bounds.low[a], c.bounds.low[a]);
            s.bounds.high[a] = std::max(s.bounds.high[a], c.bounds.high[a]);
          } else if (n.kind == NodeKind::intersect || n.kind == NodeKind::smooth_intersect) {
            s.bounds.low[a] = std::max(s.bounds.low[a], c.bounds.low[a]);
            s.bounds.high[a] = std::min(s.bounds.high[a], c.bounds.high[a]);
          }
      }
      if (smooth) {
        s.feature = std::min(s.feature, k[0]);
        for (int a = 0; a < 3; ++a) {  // a blend can bulge by up to k / 4
          s.bounds.low[a] -= k[0];
          s.bounds.high[a] += k[0];
        }
      }
      return s;
    }
    case NodeKind::transform: {
      expects(15, 1);
      if (!(k[12] > 0 && k[13] > 0 && k[14] > 0))
        throw std::invalid_argument("implicit shape: scales must be positive");
      const Summary c = summarize(n.children[0]);
      Summary s{c.distance && k[12] == k[13] && k[13] == k[14],
                c.feature * std::min({k[12], k[13], k[14]}),
                {{1e300, 1e300, 1e300}, {-1e300, -1e300, -1e300}},
                c.bounded};
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3d local{corner & 1 ? c.bounds.high.x : c.bounds.low.x, corner & 2 ? c.bounds.high.y : c.bounds.low.y,
                          corner & 4 ? c.bounds.high.z : c.bounds.low.z};
        const Vec3d scaled{local.x * k[12], local.y * k[13], local.z * k[14]};
        const Vec3d world = Vec3d{k[0], k[1], k[2]} + scaled.x * Vec3d{k[3], k[4], k[5]} +
                            scaled.y * Vec3d{k[6], k[7], k[8]} + scaled.z * Vec3d{k[9], k[10], k[11]};
        for (int a = 0; a < 3; ++a) {
          s.bounds.low[a] = std::min(s.bounds.low[a], world[a]);
          s.bounds.high[a] = std::max(s.bounds.high[a], world[a]);
        }
      }
      return s;
    }
  }
  return {false, 1, box_bounds({1, 1, 1})};
}

ImplicitNode node(NodeKind kind, std::vector<double> parameters, std::vector<ImplicitNode> children = {}) {
  return {kind, std::move(parameters), std::move(children)};
}

ImplicitNode translated(ImplicitNode child, Vec3d t) {
  if (t == Vec3d{}) return child;
  return node(NodeKind::transform, {t.x, t.y, t.z, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1}, {std::move(child)});
}

struct NamedShape {
  std::string_view name;
  std::vector<std::pair<std::string, double>> defaults;
  std::function<ImplicitNode(const std::vector<double>&)> build;
};

const std::vector<NamedShape>& named_shapes() {
  static const std::vector<NamedShape> all = {
      {"sphere", {{"r", 1}}, [](const auto& p) { return node(NodeKind::sphere, {p[0]}); }},
      {"box",
       {{"a", 1}, {"b", 0.6}, {"c", 0.4}},
       [](const auto& p) {
         return node(NodeKind::box, {p[0], p[1], p[2]});
       }},
      {"rounded_box",
       {{"a", 1}, {"b", 0.6}, {"c", 0.4}, {"radius", 0.2}},
       [](const auto& p) {
         return node(NodeKind::rounded_box, {p[0], p[1], p[2], p[3]});
       }},
      {"torus",
       {{"R", 1}, {"r", 0.4}},
       [](const auto& p) {
         return node(NodeKind::torus, {p[0], p[1]});
       }},
      {"capsule",
       {{"r", 0.4}, {"length", 1.2}},
       [](const auto& p) {
         return node(NodeKind::capsule, {p[0], p[1]});
       }},
      {"cylinder",
       {{"r", 0.5}, {"h", 1.5}},
       [](const auto& p) {
         return node(NodeKind::cylinder, {p[0], p[1]});
       }},
      {"tanglecube", {{"size", 0.4}}, [](const auto& p) { return node(NodeKind::tanglecube, {p[0]}); }},
      {"blobby",
       {{"threshold", 0.5}, {"b", 4}},
       [](const auto& p) {
         return node(NodeKind::blobby, {p[0], p[1], -0.45, 0, 0, 0.45, 0, 0, 0, 0.5, 0.2});
       }},
      // Cut by the unit sphere so that it is closed: Mesh_3 needs a bounded surface (creases at the rims).
      {"double_cone",
       {{"angle", 30}},
       [](const auto& p) {
         return node(NodeKind::intersect, {}, {node(NodeKind::double_cone, {p[0]}), node(NodeKind::sphere, {1})});
       }},
      {"csg_union",
       {},
       [](const auto&) {
         return node(NodeKind::unite, {},
                     {node(NodeKind::sphere, {0.6}), translated(node(NodeKind::box, {0.5, 0.5, 0.5}), {0.6, 0, 0})});
       }},
      {"csg_smooth",
       {{"k", 0.2}},
       [](const auto& p) {
         return node(NodeKind::smooth_unite, {p[0]},
                     {node(NodeKind::sphere, {0.6}), translated(node(NodeKind::box, {0.5, 0.5, 0.5}), {0.6, 0, 0})});
       }},
  };
  return all;
}

}  // namespace

namespace {

// Whether a bounded shape's bounds and feature size lie within [1 / limit, limit].
bool within(const ImplicitShape& shape, double limit) {
  const Bounds b = shape.bounds();
  const double extent = max_abs_component(b.high - b.low);
  const double reach = std::max(max_abs_component(b.low), max_abs_component(b.high));
  return reach <= limit && extent >= 1 / limit && shape.feature_size() >= 1 / limit;
}

}  // namespace

std::string unpolygonizable_reason(const ImplicitShape& shape) {
  if (!shape.is_bounded())
    return "the surface is not bounded (a plane or a cone reaches infinity): intersect it with a bounded shape";
  // The shape's functions square coordinates and distances: beyond these they overflow or vanish in double.
  if (!within(shape, 1e100))
    return "the shape's size or position lies beyond 1e+-100 (its function squares coordinates): rescale it";
  return {};
}

std::string float_unevaluable_reason(const ImplicitShape& shape) {
  if (shape.is_bounded() && !within(shape, 1e12))
    return "the shape's size or position lies beyond 1e+-12, where float's squares overflow or vanish: rescale it "
           "or evaluate in double";
  return {};
}

ImplicitShape::ImplicitShape(ImplicitNode root) : root_(std::move(root)) {
  const Summary s = summarize(root_);
  is_distance_ = s.distance;
  is_bounded_ = s.bounded;
  feature_size_ = s.feature;
  const Vec3d margin = 0.1 * (s.bounds.high - s.bounds.low) + Vec3d{1e-3, 1e-3, 1e-3} * s.feature;
  bounds_ = {s.bounds.low - margin, s.bounds.high + margin};
}

template <class T>
T ImplicitShape::evaluate(Vec3<T> p) const {
  return evaluate_node(root_, p);
}

ImplicitShape::ValueGradient ImplicitShape::analytic(Vec3d p) const {
  return analytic_node(root_, p);
}

double ImplicitShape::crease_margin(Vec3d p) const {
  return crease_margin_node(root_, p);
}

template float ImplicitShape::evaluate(Vec3<float>) const;
template double ImplicitShape::evaluate(Vec3<double>) const;
template Dual<float> ImplicitShape::evaluate(Vec3<Dual<float>>) const;
template Dual<double> ImplicitShape::evaluate(Vec3<Dual<double>>) const;

std::span<const std::string_view> implicit_shape_names() {
  static const std::vector<std::string_view> names = [] {
    std::vector<std::string_view> list;
    for (const NamedShape& s : named_shapes()) list.push_back(s.name);
    return list;
  }();
  return names;
}

ImplicitShape make_implicit_shape(std::string_view name, std::span<const std::pair<std::string, double>> settings) {
  for (const NamedShape& shape : named_shapes()) {
    if (shape.name != name) continue;
    std::vector<double> values;
    for (const auto& d : shape.defaults) values.push_back(d.second);
    Vec3d centre{};
    for (const auto& [key, value] : settings) {
      if (!std::isfinite(value)) throw std::invalid_argument(std::string(name) + ": " + key + " must be finite");
      if (key == "cx" || key == "cy" || key == "cz") {
        centre[key[1] - 'x'] = value;
        continue;
      }
      std::size_t i = 0;
      while (i < shape.defaults.size() && shape.defaults[i].first != key) ++i;
      if (i == shape.defaults.size()) {
        std::string valid;
        for (const auto& d : shape.defaults) valid += d.first + ", ";
        throw std::invalid_argument(std::string(name) + " has no parameter '" + key + "' (it has " + valid +
                                    "cx, cy, cz)");
      }
      if (!(value > 0)) throw std::invalid_argument(std::string(name) + ": " + key + " must be positive");
      values[i] = value;
    }
    return ImplicitShape(translated(shape.build(values), centre));
  }
  std::string valid;
  for (const std::string_view n : implicit_shape_names()) valid += (valid.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown implicit shape '" + std::string(name) + "' (known: " + valid + ")");
}

}  // namespace normals::implicit

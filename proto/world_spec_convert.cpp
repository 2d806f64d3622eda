#include "proto/world_spec_convert.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <variant>

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>
#include <glm/geometric.hpp>

namespace cave {
namespace {

glm::dvec3 FromProto(const pb::Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

void ToProto(const glm::dvec3& v, pb::Vec3* out) {
  out->set_x(v.x);
  out->set_y(v.y);
  out->set_z(v.z);
}

// A cylinder axis of any finite non-zero length, as a unit vector. Axes already of unit
// length (to 1e-12) are kept as they are, so that specs round-trip bit for bit.
bool UnitAxis(const glm::dvec3& axis, glm::dvec3* out) {
  const double length = glm::length(axis);
  if (!std::isfinite(length) || !(length > 0.0)) return false;
  *out = std::abs(length - 1.0) <= 1e-12 ? axis : axis / length;
  return true;
}

Expected<Shape> ShapeFromProto(const pb::Primitive& p) {
  switch (p.shape_case()) {
    case pb::Primitive::kSphere:
      return Shape(Sphere{FromProto(p.sphere().center()), p.sphere().radius()});
    case pb::Primitive::kEllipsoid:
      return Shape(Ellipsoid{FromProto(p.ellipsoid().center()), FromProto(p.ellipsoid().radii())});
    case pb::Primitive::kBox:
      return Shape(Box{FromProto(p.box().center()), FromProto(p.box().half_extents())});
    case pb::Primitive::kCylinder: {
      const pb::Cylinder& c = p.cylinder();
      Cylinder cylinder;  // absent, the axis keeps the domain default (0, 1, 0)
      cylinder.center = FromProto(c.center());
      cylinder.half_length = c.half_length();
      cylinder.radius = c.radius();
      if (c.has_axis() && !UnitAxis(FromProto(c.axis()), &cylinder.axis)) {
        return Unexpected("cylinder axis must be finite and non-zero");
      }
      return Shape(cylinder);
    }
    case pb::Primitive::kCapsule:
      return Shape(
          Capsule{FromProto(p.capsule().a()), FromProto(p.capsule().b()), p.capsule().radius()});
    case pb::Primitive::SHAPE_NOT_SET:
      break;
  }
  return Unexpected("no shape (set one of sphere, ellipsoid, box, cylinder, capsule)");
}

void ShapeToProto(const Shape& shape, pb::Primitive* out) {
  struct Visitor {
    pb::Primitive* out;
    void operator()(const Sphere& s) const {
      ToProto(s.center, out->mutable_sphere()->mutable_center());
      out->mutable_sphere()->set_radius(s.radius);
    }
    void operator()(const Ellipsoid& e) const {
      ToProto(e.center, out->mutable_ellipsoid()->mutable_center());
      ToProto(e.radii, out->mutable_ellipsoid()->mutable_radii());
    }
    void operator()(const Box& b) const {
      ToProto(b.center, out->mutable_box()->mutable_center());
      ToProto(b.half_extents, out->mutable_box()->mutable_half_extents());
    }
    void operator()(const Cylinder& c) const {
      pb::Cylinder* p = out->mutable_cylinder();
      ToProto(c.center, p->mutable_center());
      ToProto(c.axis, p->mutable_axis());
      p->set_half_length(c.half_length);
      p->set_radius(c.radius);
    }
    void operator()(const Capsule& c) const {
      ToProto(c.a, out->mutable_capsule()->mutable_a());
      ToProto(c.b, out->mutable_capsule()->mutable_b());
      out->mutable_capsule()->set_radius(c.radius);
    }
  };
  std::visit(Visitor{out}, shape);
}

Status NoiseFromProto(const pb::Noise& n, WorldNoise* out) {
  switch (n.kind()) {
    case pb::NOISE_KIND_UNSPECIFIED:
    case pb::NOISE_KIND_PERLIN:
      out->kind = NoiseKind::kPerlin;
      break;
    case pb::NOISE_KIND_SIMPLEX:
      out->kind = NoiseKind::kSimplex;
      break;
    default:
      return Unexpected("noise: unknown kind " + std::to_string(n.kind()));
  }
  if (n.has_frequency()) out->frequency = n.frequency();
  if (n.has_octaves()) out->octaves = n.octaves();
  if (n.has_seed()) out->seed = n.seed();
  return OkStatus();
}

void LayoutFromProto(const pb::Layout& l, LayoutSpec* out) {
  out->enabled = l.has_enabled() ? l.enabled() : true;
  if (l.has_extent()) out->extent = FromProto(l.extent());
  if (l.has_levels()) out->levels = l.levels();
  if (l.has_chambers_per_level()) out->chambers_per_level = l.chambers_per_level();
  if (l.chamber_radius().has_min()) out->chamber_radius_min = l.chamber_radius().min();
  if (l.chamber_radius().has_max()) out->chamber_radius_max = l.chamber_radius().max();
  if (l.tunnel_radius().has_min()) out->tunnel_radius_min = l.tunnel_radius().min();
  if (l.tunnel_radius().has_max()) out->tunnel_radius_max = l.tunnel_radius().max();
  if (l.has_tunnel_winding()) out->tunnel_winding = l.tunnel_winding();
  if (l.has_extra_connections_percent()) {
    out->extra_connections_percent = l.extra_connections_percent();
  }
  if (l.has_shafts_per_level()) out->shafts_per_level = l.shafts_per_level();
}

void LayoutToProto(const LayoutSpec& l, pb::Layout* out) {
  out->set_enabled(l.enabled);
  ToProto(l.extent, out->mutable_extent());
  out->set_levels(l.levels);
  out->set_chambers_per_level(l.chambers_per_level);
  out->mutable_chamber_radius()->set_min(l.chamber_radius_min);
  out->mutable_chamber_radius()->set_max(l.chamber_radius_max);
  out->mutable_tunnel_radius()->set_min(l.tunnel_radius_min);
  out->mutable_tunnel_radius()->set_max(l.tunnel_radius_max);
  out->set_tunnel_winding(l.tunnel_winding);
  out->set_extra_connections_percent(l.extra_connections_percent);
  out->set_shafts_per_level(l.shafts_per_level);
}

// Collects the parser's messages as "line L, column C: message" (1-based; the
// tokenizer counts from 0).
class TextErrors : public google::protobuf::io::ErrorCollector {
 public:
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (!text_.empty()) text_ += "; ";
    text_ += "line " + std::to_string(line + 1) + ", column " + std::to_string(column + 1) + ": " +
             message;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

// The contents of the regular file `path`, at most kMaxWorldFileBytes.
Expected<std::string> ReadWorldFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Unexpected(path + ": is a directory");
  const std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return Unexpected(path + ": cannot open: " + std::strerror(errno));
  // Read one byte past the cap, so that a file that grows or lies about its size (a
  // pipe, /proc) is still caught.
  std::string out(kMaxWorldFileBytes + 1, '\0');
  const size_t n = std::fread(out.data(), 1, out.size(), f.get());
  if (std::ferror(f.get())) return Unexpected(path + ": read error");
  if (n > kMaxWorldFileBytes) {
    return Unexpected(path + ": larger than " + std::to_string(kMaxWorldFileBytes) +
                      " bytes; not a world spec");
  }
  out.resize(n);
  return out;
}

}  // namespace

Expected<WorldSpec> WorldSpecFromProto(const pb::WorldSpec& p) {
  WorldSpec s;
  if (p.has_name()) s.name = p.name();
  if (p.has_seed()) s.seed = p.seed();
  if (p.has_voxel_size()) s.voxel_size = p.voxel_size();
  if (p.has_chunk_size()) s.chunk_size = p.chunk_size();
  if (p.has_noise()) {
    if (Status noise = NoiseFromProto(p.noise(), &s.noise); !noise)
      return Unexpected(noise.error());
  }
  if (p.has_bias()) s.bias = p.bias();
  if (p.has_cleanup_extent()) s.cleanup_extent = p.cleanup_extent();
  if (p.has_smooth_iterations()) s.smooth_iterations = p.smooth_iterations();
  if (p.has_lambda()) s.lambda = p.lambda();
  if (p.has_surface_projection()) s.surface_projection = p.surface_projection();
  if (p.has_speleothems()) {
    const pb::Speleothems& sp = p.speleothems();
    SpeleothemParams params;
    // Bound the allocation before CheckWorldSpec sees the count.
    if (sp.families_size() > kMaxSpeleothemFamilies) {
      return Unexpected("speleothems: at most " + std::to_string(kMaxSpeleothemFamilies) +
                        " families");
    }
    for (const pb::SpeleothemFamily& f : sp.families()) {
      params.families.push_back({f.count(), f.min_radius(), f.max_radius(), f.scale()});
    }
    if (sp.has_ratio()) params.ratio = sp.ratio();
    s.speleothems = params;
  }
  if (static_cast<size_t>(p.primitives_size()) > kMaxWorldPrimitives) {
    return Unexpected("too many primitives: at most " + std::to_string(kMaxWorldPrimitives));
  }
  s.primitives.reserve(static_cast<size_t>(p.primitives_size()));
  for (int i = 0; i < p.primitives_size(); ++i) {
    const pb::Primitive& pp = p.primitives(i);
    WorldPrimitive prim;
    Expected<Shape> shape = ShapeFromProto(pp);
    if (!shape) return Prefixed("primitive " + std::to_string(i), shape);
    prim.shape = *std::move(shape);
    if (pp.has_core()) prim.core = pp.core();
    prim.chamber = pp.chamber();
    if (pp.has_seed()) prim.seed = pp.seed();
    s.primitives.push_back(prim);
  }
  if (p.has_layout()) LayoutFromProto(p.layout(), &s.layout);
  if (p.has_spawn()) s.spawn = FromProto(p.spawn());
  if (Status problem = CheckWorldSpec(s); !problem) return Unexpected(problem.error());
  return s;
}

pb::WorldSpec WorldSpecToProto(const WorldSpec& s) {
  pb::WorldSpec p;
  p.set_name(s.name);
  p.set_seed(s.seed);
  p.set_voxel_size(s.voxel_size);
  p.set_chunk_size(s.chunk_size);
  pb::Noise* noise = p.mutable_noise();
  noise->set_kind(s.noise.kind == NoiseKind::kSimplex ? pb::NOISE_KIND_SIMPLEX
                                                      : pb::NOISE_KIND_PERLIN);
  noise->set_frequency(s.noise.frequency);
  noise->set_octaves(s.noise.octaves);
  if (s.noise.seed) noise->set_seed(*s.noise.seed);
  p.set_bias(s.bias);
  p.set_cleanup_extent(s.cleanup_extent);
  p.set_smooth_iterations(s.smooth_iterations);
  p.set_lambda(s.lambda);
  p.set_surface_projection(s.surface_projection);
  if (s.speleothems) {
    pb::Speleothems* sp = p.mutable_speleothems();
    for (const SpeleothemFamily& f : s.speleothems->families) {
      pb::SpeleothemFamily* pf = sp->add_families();
      pf->set_count(f.count);
      pf->set_min_radius(f.min_radius);
      pf->set_max_radius(f.max_radius);
      pf->set_scale(f.scale);
    }
    sp->set_ratio(s.speleothems->ratio);
  }
  for (const WorldPrimitive& prim : s.primitives) {
    pb::Primitive* pp = p.add_primitives();
    ShapeToProto(prim.shape, pp);
    pp->set_core(prim.core);
    pp->set_chamber(prim.chamber);
    if (prim.seed) pp->set_seed(*prim.seed);
  }
  LayoutToProto(s.layout, p.mutable_layout());
  if (s.spawn) ToProto(*s.spawn, p.mutable_spawn());
  return p;
}

Expected<WorldSpec> ParseWorldSpecText(const std::string& text) {
  TextErrors errors;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  pb::WorldSpec proto;
  if (!parser.ParseFromString(text, &proto)) {
    return Unexpected(errors.text().empty() ? "cannot parse the world spec" : errors.text());
  }
  return WorldSpecFromProto(proto);
}

Expected<WorldSpec> LoadWorldSpec(const std::string& name_or_path) {
  if (name_or_path == "default") return ParseWorldSpecText(std::string(DefaultWorldText()));
  const Expected<std::string> text = ReadWorldFile(name_or_path);
  if (!text) return Unexpected(text.error());
  Expected<WorldSpec> spec = ParseWorldSpecText(*text);
  if (!spec) return Prefixed(name_or_path, spec);
  return spec;
}

}  // namespace cave

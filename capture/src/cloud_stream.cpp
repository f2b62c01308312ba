#include "wavanim/capture/cloud_stream.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <glm/geometric.hpp>

#include "wavanim/base/binary_io.h"
#include "wavanim/bake/codec/reference_decoder.h"
#include "wavanim/bake/codec/wavelet_clip_encoder.h"
#include "wavanim/base/error.h"
#include "wavanim/bake/metrics.h"
#include "wavanim/capture/image_codec.h"
#include "wavanim/runtime/crc32.h"
#include "wavanim/runtime/wavelet_clip.h"

namespace wavanim::capture {

namespace {

constexpr char kMagic[4] = {'W', 'P', 'C', 'S'};
constexpr std::uint32_t kVersion = 1;
constexpr double kModelRadiusUnit = 0.0005;  // metres per unit of the model's 16-bit radius
constexpr double kLinkReach = 0.10;          // frame points farther from every link are not the subject
constexpr std::uint32_t kMaxLinks = 4096, kMaxFrames = 1'000'000;
constexpr std::uint64_t kMaxGridCells = 1u << 22, kMaxAtlasPixels = 1u << 24;
constexpr float kMaxExtent = 1e4f;  // metres: any cylinder value beyond it is refused

// A link's cylinder, in its joint's frame: points are (angle, along, radius).
struct Cylinder {
  glm::vec3 origin{0.0f}, axis{0, 1, 0}, reference{1, 0, 0};
  float v_min = 0.0f, v_max = 1.0f, radius = 0.05f;
  glm::vec3 binormal() const { return glm::cross(axis, reference); }
};

struct Grid {
  int width = 1, height = 1;
  int row = 0;  // first row in its atlas
  std::size_t cells() const { return static_cast<std::size_t>(width) * height; }
};

struct LinkLayout {
  int joint = 0;
  Cylinder cylinder;
  Grid model, residual;
};

Cylinder FitCylinder(const PointCloud& points, const std::vector<Capsule>& capsules) {
  Cylinder c;
  if (points.size() < 3) {  // too few points for an axis: the first capsule's
    if (!capsules.empty()) {
      c.origin = glm::vec3(0.5 * (capsules[0].a + capsules[0].b));
      const glm::dvec3 d = capsules[0].b - capsules[0].a;
      if (glm::length(d) > 1e-6) c.axis = glm::vec3(glm::normalize(d));
      c.radius = static_cast<float>(capsules[0].radius);
    }
  } else {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const glm::vec3& p : points.positions) mean += Eigen::Vector3d(p.x, p.y, p.z);
    mean /= static_cast<double>(points.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (const glm::vec3& p : points.positions) {
      const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - mean;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    solver.computeDirect(cov);
    const Eigen::Vector3d a = solver.eigenvectors().col(2);
    c.origin = glm::vec3(static_cast<float>(mean.x()), static_cast<float>(mean.y()), static_cast<float>(mean.z()));
    c.axis = glm::normalize(glm::vec3(static_cast<float>(a.x()), static_cast<float>(a.y()), static_cast<float>(a.z())));
  }
  const glm::vec3 other = std::abs(c.axis.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  c.reference = glm::normalize(glm::cross(c.axis, other));
  if (points.size() >= 3) {
    float lo = 1e30f, hi = -1e30f;
    double r = 0.0;
    for (const glm::vec3& p : points.positions) {
      const float v = glm::dot(p - c.origin, c.axis);
      lo = std::min(lo, v), hi = std::max(hi, v);
      r += glm::length(p - c.origin - v * c.axis);
    }
    c.v_min = lo, c.v_max = std::max(hi, lo + 1e-3f), c.radius = static_cast<float>(std::max(r / static_cast<double>(points.size()), 1e-3));
  }
  return c;
}

// A grid of about `cells` cells, square on the cylinder's surface.
Grid GridOf(const Cylinder& c, double cells) {
  Grid g;
  const double around = 2.0 * std::numbers::pi * c.radius, along = c.v_max - c.v_min;
  cells = std::max(cells, 1.0);
  g.width = std::clamp(static_cast<int>(std::lround(std::sqrt(cells * around / along))), 1, 4096);
  g.height = std::clamp(static_cast<int>(std::lround(cells / g.width)), 1, 4096);
  return g;
}

bool CellOf(const Cylinder& c, const Grid& g, const glm::vec3& p, int* u, int* v, float* r) {
  const glm::vec3 d = p - c.origin;
  const float along = glm::dot(d, c.axis);
  const glm::vec3 radial = d - along * c.axis;
  *r = glm::length(radial);
  const float angle = std::atan2(glm::dot(radial, c.binormal()), glm::dot(radial, c.reference));  // (-pi, pi]
  *u = std::clamp(static_cast<int>((angle / (2.0f * std::numbers::pi_v<float>) + 0.5f) * static_cast<float>(g.width)), 0, g.width - 1);
  const float t = (along - c.v_min) / (c.v_max - c.v_min);
  if (t < -0.25f || t > 1.25f) return false;  // beyond the link's extent
  *v = std::clamp(static_cast<int>(t * static_cast<float>(g.height)), 0, g.height - 1);
  return true;
}

glm::vec3 CellPoint(const Cylinder& c, const Grid& g, int u, int v, float r, glm::vec3* normal) {
  const float angle = ((static_cast<float>(u) + 0.5f) / static_cast<float>(g.width) - 0.5f) * 2.0f * std::numbers::pi_v<float>;
  const float along = c.v_min + (static_cast<float>(v) + 0.5f) / static_cast<float>(g.height) * (c.v_max - c.v_min);
  const glm::vec3 radial = std::cos(angle) * c.reference + std::sin(angle) * c.binormal();
  *normal = radial;
  return c.origin + along * c.axis + r * radial;
}

// Mean radius and colour per cell of points binned on a grid.
struct Binned {
  std::vector<float> radius;            // per cell; meaningful where count > 0
  std::vector<glm::vec3> colour;
  std::vector<int> count;
};

Binned Bin(const Cylinder& c, const Grid& g, std::span<const glm::vec3> positions, std::span<const Rgb> colours) {
  Binned b;
  b.radius.assign(g.cells(), 0.0f);
  b.colour.assign(g.cells(), glm::vec3(0.0f));
  b.count.assign(g.cells(), 0);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    int u, v;
    float r;
    if (!CellOf(c, g, positions[i], &u, &v, &r)) continue;
    const std::size_t k = static_cast<std::size_t>(v) * g.width + u;
    b.radius[k] += r;
    if (!colours.empty()) b.colour[k] += glm::vec3(colours[i][0], colours[i][1], colours[i][2]);
    ++b.count[k];
  }
  for (std::size_t k = 0; k < g.cells(); ++k)
    if (b.count[k]) b.radius[k] /= static_cast<float>(b.count[k]), b.colour[k] /= static_cast<float>(b.count[k]);
  return b;
}

std::uint8_t Byte(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

int AtlasWidth(const std::vector<LinkLayout>& links, bool model) {
  int w = 1;
  for (const LinkLayout& l : links) w = std::max(w, model ? l.model.width : l.residual.width);
  return w;
}

// The decoded model of one link: its occupied model cells as points in the
// link's frame, with colours — what both sides bin the residuals against.
struct LinkModel {
  PointCloud points;
  Binned reference;                 // binned on the residual grid
  std::vector<int> residual_cell;   // per point: its residual cell, or -1 (beyond the link's extent)
  std::vector<float> radius;        // per point
};

void DecodeModel(const std::vector<LinkLayout>& links, const GreyImage& depth, const RgbImage& colour, bool residuals, std::vector<LinkModel>* out) {
  out->assign(links.size(), LinkModel{});
  for (std::size_t l = 0; l < links.size(); ++l) {
    const LinkLayout& link = links[l];
    LinkModel& m = (*out)[l];
    for (int v = 0; v < link.model.height; ++v)
      for (int u = 0; u < link.model.width; ++u) {
        const std::size_t at = static_cast<std::size_t>(link.model.row + v) * depth.width + u;
        if (depth.pixels[at] == 0) continue;
        glm::vec3 n;
        m.points.positions.push_back(CellPoint(link.cylinder, link.model, u, v, static_cast<float>(depth.pixels[at] * kModelRadiusUnit), &n));
        m.points.normals.push_back(n);
        m.points.colors.push_back({colour.pixels[3 * at], colour.pixels[3 * at + 1], colour.pixels[3 * at + 2]});
      }
    if (!residuals) continue;
    m.reference = Bin(link.cylinder, link.residual, m.points.positions, m.points.colors);
    for (const glm::vec3& p : m.points.positions) {
      int u, v;
      float r;
      const bool inside = CellOf(link.cylinder, link.residual, p, &u, &v, &r);
      m.residual_cell.push_back(inside ? v * link.residual.width + u : -1);
      m.radius.push_back(r);
    }
  }
}

void Transform(const glm::dmat4& m, const PointCloud& in, PointCloud* out) {
  for (std::size_t i = 0; i < in.size(); ++i) {
    out->positions.emplace_back(glm::dvec3(m * glm::dvec4(glm::dvec3(in.positions[i]), 1.0)));
    out->normals.emplace_back(glm::normalize(glm::dvec3(m * glm::dvec4(glm::dvec3(in.normals[i]), 0.0))));
    out->colors.push_back(in.colors[i]);
  }
}

Clip DecodeMotion(std::string_view wclip, const std::string& file, std::shared_ptr<Skeleton>* skeleton_out) {
  WaveletClipFile clip_file;
  if (std::string e = clip_file.Assign({reinterpret_cast<const std::byte*>(wclip.data()), wclip.size()}, file); !e.empty())
    throw ImportError(file, "motion", e);
  auto skeleton = std::make_shared<Skeleton>();
  if (std::string e = ReadEmbeddedSkeleton(clip_file.clip(), skeleton.get()); !e.empty()) throw ImportError(file, "motion skeleton", e);
  if (std::string e = clip_file.clip().CheckSkeleton(*skeleton); !e.empty()) throw ImportError(file, "motion", e);
  *skeleton_out = skeleton;
  return DecodeWaveletClip(clip_file.clip(), skeleton);
}

std::vector<glm::dmat4> Pose(const Clip& clip, int f) {
  std::vector<glm::dmat4> model(static_cast<std::size_t>(clip.skeleton->joint_count()));
  ComputeModelMatrices(clip, f, model);
  return model;
}

}  // namespace

std::string EncodeCloudStream(const ArticulatedBody& body, std::span<const PointCloud> link_models, const Clip& motion,
                              std::span<const PointCloud> frames, const CloudStreamOptions& options, CloudStreamReport* report) {
  if (link_models.size() != body.links().size()) throw Error("one link model per body link is needed");
  if (motion.frame_count != static_cast<int>(frames.size())) throw Error("the motion has " + std::to_string(motion.frame_count) + " frames for " + std::to_string(frames.size()) + " clouds");
  if (options.residual_percent < 0 || options.residual_percent > 400) throw Error("residual percent must be in [0, 400]");
  if (!(options.depth_step > 0)) throw Error("the depth step must be positive");
  const bool residuals = options.residual_percent > 0;
  std::vector<LinkLayout> links(body.links().size());
  int model_rows = 0, residual_rows = 0;
  for (std::size_t l = 0; l < links.size(); ++l) {
    links[l].joint = body.links()[l].joint;
    links[l].cylinder = FitCylinder(link_models[l], body.links()[l].capsules);
    links[l].model = GridOf(links[l].cylinder, static_cast<double>(std::max<std::size_t>(link_models[l].size(), 1)));
    links[l].residual = GridOf(links[l].cylinder, std::max<double>(1.0, static_cast<double>(link_models[l].size()) * options.residual_percent / 100.0));
    links[l].model.row = model_rows, model_rows += links[l].model.height;
    links[l].residual.row = residual_rows, residual_rows += links[l].residual.height;
  }
  // The model atlas: radius (16-bit, 0 = empty) and colour.
  GreyImage model_depth{AtlasWidth(links, true), model_rows, {}};
  model_depth.pixels.assign(static_cast<std::size_t>(model_depth.width) * model_rows, 0);
  RgbImage model_colour{model_depth.width, model_rows, std::vector<std::uint8_t>(model_depth.pixels.size() * 3, 128)};
  for (std::size_t l = 0; l < links.size(); ++l) {
    const Binned b = Bin(links[l].cylinder, links[l].model, link_models[l].positions, link_models[l].colors);
    for (int v = 0; v < links[l].model.height; ++v)
      for (int u = 0; u < links[l].model.width; ++u) {
        const std::size_t k = static_cast<std::size_t>(v) * links[l].model.width + u;
        if (!b.count[k]) continue;
        const std::size_t at = static_cast<std::size_t>(links[l].model.row + v) * model_depth.width + u;
        model_depth.pixels[at] = static_cast<std::uint16_t>(std::clamp<long>(std::lround(b.radius[k] / kModelRadiusUnit), 1, 65535));
        for (int c = 0; c < 3; ++c) model_colour.pixels[3 * at + c] = Byte(b.colour[k][c]);
      }
  }
  JpegEncoder jpeg(options.jpeg_quality);
  const std::string model_depth_png = EncodePng(model_depth, 16);
  const std::string model_colour_jpeg = jpeg.Encode(model_colour);
  // What the decoder will have: the decoded model and motion.
  JpegDecoder jpeg_decoder;
  if (std::string e = jpeg_decoder.LoadTables(jpeg.tables()); !e.empty()) throw Error(e);
  RgbImage decoded_colour;
  if (std::string e = jpeg_decoder.Decode(model_colour_jpeg, model_colour.width, model_colour.height, &decoded_colour); !e.empty()) throw Error(e);
  std::vector<LinkModel> decoded_model;
  DecodeModel(links, model_depth, decoded_colour, residuals, &decoded_model);

  BakeSettings bake;
  bake.target = BakeTarget::kMaxVirtualVertexError;
  bake.value = options.motion_error_cm;
  const BakeResult baked = BakeWaveletClip(motion, bake);
  std::shared_ptr<Skeleton> skeleton;
  const Clip decoded_motion = DecodeMotion(baked.bytes, "motion", &skeleton);

  ByteWriter w;
  w.bytes().append(kMagic, 4);
  w.U32(kVersion);
  w.U32(static_cast<std::uint32_t>(frames.size()));
  w.F64(motion.sample_rate);
  w.U32(static_cast<std::uint32_t>(options.residual_percent));
  w.F64(options.depth_step);
  w.U32(static_cast<std::uint32_t>(links.size()));
  for (const LinkLayout& l : links) {
    w.U32(static_cast<std::uint32_t>(l.joint));
    for (const glm::vec3* v : {&l.cylinder.origin, &l.cylinder.axis, &l.cylinder.reference})
      for (int a = 0; a < 3; ++a) w.F32((*v)[a]);
    w.F32(l.cylinder.v_min), w.F32(l.cylinder.v_max), w.F32(l.cylinder.radius);
    w.U32(static_cast<std::uint32_t>(l.model.width)), w.U32(static_cast<std::uint32_t>(l.model.height));
    w.U32(static_cast<std::uint32_t>(l.residual.width)), w.U32(static_cast<std::uint32_t>(l.residual.height));
  }
  w.String(jpeg.tables());
  const std::size_t model_start = w.size();
  w.String(model_depth_png);
  w.String(model_colour_jpeg);
  const std::size_t motion_start = w.size();
  w.String(baked.bytes);
  const std::size_t residual_start = w.size();
  std::size_t depth_bytes = 0, colour_bytes = 0;
  if (residuals) {
    const int width = AtlasWidth(links, false);
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const std::vector<glm::dmat4> model = Pose(decoded_motion, static_cast<int>(f));
      const PointCloud& cloud = frames[f];
      std::vector<float> distance;
      const std::vector<int> segment = body.Segment(cloud.positions, model, &distance);
      std::vector<std::vector<glm::vec3>> local(links.size());
      std::vector<std::vector<Rgb>> colours(links.size());
      std::vector<glm::dmat4> to_link(links.size());
      for (std::size_t l = 0; l < links.size(); ++l) to_link[l] = glm::inverse(model[static_cast<std::size_t>(links[l].joint)]);
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (distance[i] > kLinkReach) continue;
        const std::size_t l = static_cast<std::size_t>(segment[i]);
        local[l].emplace_back(glm::dvec3(to_link[l] * glm::dvec4(glm::dvec3(cloud.positions[i]), 1.0)));
        colours[l].push_back(cloud.has_colors() ? cloud.colors[i] : Rgb{128, 128, 128});
      }
      GreyImage depth{width, residual_rows, std::vector<std::uint16_t>(static_cast<std::size_t>(width) * residual_rows, 0)};
      RgbImage colour{width, residual_rows, std::vector<std::uint8_t>(depth.pixels.size() * 3, 128)};
      for (std::size_t l = 0; l < links.size(); ++l) {
        const LinkLayout& link = links[l];
        const Binned now = Bin(link.cylinder, link.residual, local[l], colours[l]);
        const Binned& ref = decoded_model[l].reference;
        for (int v = 0; v < link.residual.height; ++v)
          for (int u = 0; u < link.residual.width; ++u) {
            const std::size_t k = static_cast<std::size_t>(v) * link.residual.width + u;
            if (!now.count[k]) continue;
            const std::size_t at = static_cast<std::size_t>(link.residual.row + v) * width + u;
            const float base = ref.count[k] ? ref.radius[k] : link.cylinder.radius;
            depth.pixels[at] = static_cast<std::uint16_t>(std::clamp<long>(std::lround((now.radius[k] - base) / options.depth_step) + 128, 1, 255));
            const glm::vec3 base_colour = ref.count[k] ? ref.colour[k] : glm::vec3(128.0f);
            for (int c = 0; c < 3; ++c) colour.pixels[3 * at + c] = Byte(now.colour[k][c] - base_colour[c] + 128.0f);
          }
      }
      const std::string depth_png = EncodePng(depth, 8), colour_jpeg = jpeg.Encode(colour);
      w.String(depth_png);
      w.String(colour_jpeg);
      depth_bytes += depth_png.size() + 4, colour_bytes += colour_jpeg.size() + 4;
    }
  }
  const std::uint32_t crc = Crc32(w.bytes().data(), w.size());
  w.U32(crc);
  if (report) {
    report->bytes = w.size();
    report->model_bytes = motion_start - model_start;
    report->motion_bytes = residual_start - motion_start;
    report->residual_bytes = w.size() - 4 - residual_start;
    report->residual_depth_bytes = depth_bytes;
    report->residual_colour_bytes = colour_bytes;
    report->raw_bytes = 0;
    for (const PointCloud& c : frames) report->raw_bytes += c.size() * 27;
  }
  return std::move(w.bytes());
}

struct CloudStreamReader::State {
  std::string bytes, file;
  int frames = 0, residual_percent = 0;
  double rate = 30.0, depth_step = 0.002;
  std::vector<LinkLayout> links;
  int residual_width = 1, residual_rows = 0;
  std::shared_ptr<Skeleton> skeleton;
  Clip motion;
  std::vector<LinkModel> model;
  std::string jpeg_tables;
  std::vector<std::pair<std::size_t, std::size_t>> depth_images, colour_images;  // offset, size per frame
};

CloudStreamReader::CloudStreamReader(std::string bytes, const std::string& file) : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.bytes = std::move(bytes);
  s.file = file;
  if (s.bytes.size() < 8 || std::memcmp(s.bytes.data(), kMagic, 4) != 0) throw ImportError(file, "byte 0", "not a .wpcs stream (no WPCS magic)");
  std::uint32_t stored_crc;
  std::memcpy(&stored_crc, s.bytes.data() + s.bytes.size() - 4, 4);
  if (Crc32(s.bytes.data(), s.bytes.size() - 4) != stored_crc) throw ImportError(file, "", "CRC mismatch: the stream is corrupt or truncated");
  ByteReader r(std::string_view(s.bytes).substr(0, s.bytes.size() - 4), file);
  r.Skip(4, "magic");
  if (const std::uint32_t v = r.U32("version"); v != kVersion) r.Fail(4, "version " + std::to_string(v) + " (this reader knows " + std::to_string(kVersion) + ")");
  const std::size_t frames_at = r.position();
  const std::uint32_t frames = r.U32("frame count");
  if (frames == 0 || frames > kMaxFrames) r.Fail(frames_at, "frame count " + std::to_string(frames) + " is not in [1, " + std::to_string(kMaxFrames) + "]");
  s.frames = static_cast<int>(frames);
  s.rate = r.Finite("sample rate");
  const std::uint32_t percent = r.U32("residual percent");
  if (percent > 400) r.Fail(r.position() - 4, "residual percent " + std::to_string(percent) + " exceeds 400");
  s.residual_percent = static_cast<int>(percent);
  s.depth_step = r.Finite("depth step");
  if (!(s.depth_step > 0 && s.depth_step < 1)) r.Fail(r.position() - 8, "depth step out of range");
  const std::size_t links_at = r.position();
  const std::uint32_t links = r.U32("link count");
  if (links == 0 || links > kMaxLinks || links > r.remaining() / 68) r.Fail(links_at, "link count " + std::to_string(links) + " does not fit");  // 68 bytes a link
  s.links.resize(links);
  int model_width = 1;
  int model_rows = 0;
  for (LinkLayout& l : s.links) {
    const std::size_t at = r.position();
    l.joint = static_cast<int>(r.U32("link joint"));
    float v[12];
    for (float& x : v) {
      std::uint32_t bits = r.U32("link cylinder");
      std::memcpy(&x, &bits, 4);
      if (!std::isfinite(x)) r.Fail(r.position() - 4, "a link cylinder value is not finite");
    }
    l.cylinder.origin = {v[0], v[1], v[2]}, l.cylinder.axis = {v[3], v[4], v[5]}, l.cylinder.reference = {v[6], v[7], v[8]};
    l.cylinder.v_min = v[9], l.cylinder.v_max = v[10], l.cylinder.radius = v[11];
    // Unit, perpendicular axes and extents a body can have (|x| <= 10 km), so
    // that no decoded point overflows a float.
    bool sane = std::abs(glm::length(l.cylinder.axis) - 1.0f) <= 1e-3f && std::abs(glm::length(l.cylinder.reference) - 1.0f) <= 1e-3f &&
                std::abs(glm::dot(l.cylinder.axis, l.cylinder.reference)) <= 1e-3f && l.cylinder.v_max > l.cylinder.v_min &&
                l.cylinder.radius > 0 && l.cylinder.radius <= kMaxExtent;
    for (const float x : v) sane = sane && std::abs(x) <= kMaxExtent;
    if (!sane) r.Fail(at, "a link cylinder is degenerate or out of range");
    for (Grid* g : {&l.model, &l.residual}) {
      g->width = static_cast<int>(r.U32("grid width"));
      g->height = static_cast<int>(r.U32("grid height"));
      if (g->width < 1 || g->height < 1 || g->cells() > kMaxGridCells) r.Fail(r.position() - 8, "a link grid is empty or too large");
    }
    l.model.row = model_rows, model_rows += l.model.height;
    l.residual.row = s.residual_rows, s.residual_rows += l.residual.height;
    model_width = std::max(model_width, l.model.width);
    s.residual_width = std::max(s.residual_width, l.residual.width);
  }
  if (static_cast<std::uint64_t>(model_width) * model_rows > kMaxAtlasPixels || static_cast<std::uint64_t>(s.residual_width) * s.residual_rows > kMaxAtlasPixels)
    r.Fail(links_at, "the grids make an atlas larger than " + std::to_string(kMaxAtlasPixels) + " pixels");
  s.jpeg_tables = r.String("JPEG tables", 1 << 16);
  const std::size_t model_at = r.position();
  const std::string model_depth = r.String("model radius image", static_cast<std::uint32_t>(std::min<std::size_t>(r.remaining(), 0xffffffffu)));
  const std::string model_colour = r.String("model colour image", static_cast<std::uint32_t>(std::min<std::size_t>(r.remaining(), 0xffffffffu)));
  const std::size_t motion_at = r.position();
  const std::string wclip = r.String("motion", static_cast<std::uint32_t>(std::min<std::size_t>(r.remaining(), 0xffffffffu)));
  s.motion = DecodeMotion(wclip, file, &s.skeleton);
  if (s.motion.frame_count != s.frames) r.Fail(motion_at, "the motion has " + std::to_string(s.motion.frame_count) + " frames, the stream " + std::to_string(s.frames));
  for (const LinkLayout& l : s.links)
    if (l.joint < 0 || l.joint >= s.skeleton->joint_count()) r.Fail(links_at, "a link's joint " + std::to_string(l.joint) + " is not in the skeleton");
  // The posed joints stay within reach of a body, at every frame (a motion
  // may be finite and still throw a point to infinity).
  for (int f = 0; f < s.frames; ++f)
    for (const glm::dmat4& m : Pose(s.motion, f))
      for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 3; ++k)
          if (!(std::abs(m[c][k]) <= kMaxExtent))
            r.Fail(motion_at, "the motion moves a joint out of range at frame " + std::to_string(f));
  if (s.residual_percent > 0) {
    for (int f = 0; f < s.frames; ++f) {
      for (auto* list : {&s.depth_images, &s.colour_images}) {
        const std::size_t at = r.position();
        const std::uint32_t size = r.U32("residual image size");
        r.Skip(size, "a residual image");
        list->push_back({at + 4, size});
      }
    }
  }
  if (r.remaining() != 0) r.Fail(r.position(), std::to_string(r.remaining()) + " bytes after the last frame");
  // The model, decoded now: every frame needs it.
  GreyImage depth;
  if (std::string e = DecodePng(model_depth, static_cast<std::uint64_t>(model_width) * model_rows, &depth); !e.empty()) throw ImportError(file, "byte " + std::to_string(model_at), e);
  if (depth.width != model_width || depth.height != model_rows) throw ImportError(file, "byte " + std::to_string(model_at), "the model radius image is not the size its grids make");
  JpegDecoder jpeg;
  if (std::string e = jpeg.LoadTables(s.jpeg_tables); !e.empty()) throw ImportError(file, "JPEG tables", e);
  RgbImage colour;
  if (std::string e = jpeg.Decode(model_colour, model_width, model_rows, &colour); !e.empty()) throw ImportError(file, "model colour image", e);
  DecodeModel(s.links, depth, colour, s.residual_percent > 0, &s.model);
}

CloudStreamReader::~CloudStreamReader() = default;
int CloudStreamReader::frame_count() const { return state_->frames; }
double CloudStreamReader::sample_rate() const { return state_->rate; }
int CloudStreamReader::residual_percent() const { return state_->residual_percent; }
const Clip& CloudStreamReader::motion() const { return state_->motion; }

PointCloud CloudStreamReader::DecodeFrameWithoutResiduals(int f) const {
  const State& s = *state_;
  const std::vector<glm::dmat4> model = Pose(s.motion, f);
  PointCloud out;
  for (std::size_t l = 0; l < s.links.size(); ++l) Transform(model[static_cast<std::size_t>(s.links[l].joint)], s.model[l].points, &out);
  return out;
}

PointCloud CloudStreamReader::DecodeFrame(int f) const {
  const State& s = *state_;
  if (s.residual_percent == 0) return DecodeFrameWithoutResiduals(f);
  const std::string_view bytes(s.bytes);
  const auto [depth_at, depth_size] = s.depth_images[static_cast<std::size_t>(f)];
  const auto [colour_at, colour_size] = s.colour_images[static_cast<std::size_t>(f)];
  const std::uint64_t pixels = static_cast<std::uint64_t>(s.residual_width) * s.residual_rows;
  GreyImage depth;
  if (std::string e = DecodePng(bytes.substr(depth_at, depth_size), pixels, &depth); !e.empty()) throw ImportError(s.file, "byte " + std::to_string(depth_at), e);
  if (depth.width != s.residual_width || depth.height != s.residual_rows) throw ImportError(s.file, "byte " + std::to_string(depth_at), "a residual image is not the size its grids make");
  JpegDecoder jpeg;
  if (std::string e = jpeg.LoadTables(s.jpeg_tables); !e.empty()) throw ImportError(s.file, "JPEG tables", e);
  RgbImage colour;
  if (std::string e = jpeg.Decode(bytes.substr(colour_at, colour_size), s.residual_width, s.residual_rows, &colour); !e.empty())
    throw ImportError(s.file, "byte " + std::to_string(colour_at), e);
  const std::vector<glm::dmat4> model = Pose(s.motion, f);
  PointCloud out;
  auto residual_colour = [&](std::size_t at, int c) { return static_cast<float>(colour.pixels[3 * at + static_cast<std::size_t>(c)]) - 128.0f; };
  for (std::size_t l = 0; l < s.links.size(); ++l) {
    const LinkLayout& link = s.links[l];
    const LinkModel& lm = s.model[l];
    const glm::dmat4& m = model[static_cast<std::size_t>(link.joint)];
    auto emit = [&](const glm::vec3& p, const glm::vec3& n, const glm::vec3& rgb) {
      out.positions.emplace_back(glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0)));
      out.normals.emplace_back(glm::normalize(glm::dvec3(m * glm::dvec4(glm::dvec3(n), 0.0))));
      out.colors.push_back({Byte(rgb.x), Byte(rgb.y), Byte(rgb.z)});
    };
    auto atlas = [&](int k) { return static_cast<std::size_t>(link.residual.row + k / link.residual.width) * s.residual_width + static_cast<std::size_t>(k % link.residual.width); };
    // Model points whose residual cell has points now, moved by its radius
    // and colour residuals (at every resolution the model's density is kept).
    for (std::size_t i = 0; i < lm.points.size(); ++i) {
      const int k = lm.residual_cell[i];
      if (k < 0) continue;
      const std::size_t at = atlas(k);
      if (depth.pixels[at] == 0) continue;
      const float dr = static_cast<float>((static_cast<int>(depth.pixels[at]) - 128) * s.depth_step);
      const glm::vec3 radial = lm.points.normals[i];  // the cylinder's radial direction at the point
      const glm::vec3 p = lm.points.positions[i] + (std::max(0.0f, lm.radius[i] + dr) - lm.radius[i]) * radial;
      const Rgb& c = lm.points.colors[i];
      emit(p, radial, glm::vec3(c[0] + residual_colour(at, 0), c[1] + residual_colour(at, 1), c[2] + residual_colour(at, 2)));
    }
    // Cells with points now where the model has none: one point at the cell.
    for (int k = 0; k < static_cast<int>(link.residual.cells()); ++k) {
      const std::size_t at = atlas(k);
      if (depth.pixels[at] == 0 || lm.reference.count[static_cast<std::size_t>(k)]) continue;
      const float r = std::max(0.0f, link.cylinder.radius + static_cast<float>((static_cast<int>(depth.pixels[at]) - 128) * s.depth_step));
      glm::vec3 n;
      const glm::vec3 p = CellPoint(link.cylinder, link.residual, k % link.residual.width, k / link.residual.width, r, &n);
      emit(p, n, glm::vec3(128.0f + residual_colour(at, 0), 128.0f + residual_colour(at, 1), 128.0f + residual_colour(at, 2)));
    }
  }
  return out;
}

}  // namespace wavanim::capture

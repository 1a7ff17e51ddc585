/// @file
/// film::sim's renderer: one ray per pixel through the pinhole camera of the agent, against the
/// scene's axis-aligned boxes, giving planar depth (metres, as AI2-THOR reports it), an instance-id
/// image, a category image and flat-shaded RGB (DESIGN.md §4; FILM_SPEC §1.1, §6.1).
///
/// Acceleration: every frame the boxes are projected once (corners clipped against the near plane)
/// into a screen-space uniform grid of `tile_px × tile_px` tiles; each tile keeps its boxes sorted by
/// nearest planar depth. Pixels are then traced tile by tile, a box at a time over the tile's pixels
/// (a coherent, vectorisable slab test), and a tile stops as soon as its next box starts farther than
/// every pixel's current hit. The result is exactly the nearest hit along each pixel's ray (the
/// binning is conservative); tests compare it with a brute-force ray caster.
///
/// Geometry rules (`build_geometry`): structures and active, not-held objects are boxes; a receptacle
/// that holds objects `inside` is a shell of five thin panels open on its `opening` face — except an
/// openable one while it is closed, which is solid, so the contents of closed receptacles are hidden;
/// an object shut in a closed receptacle (`scene::is_shut_in`) is not drawn at all, so a part that
/// sticks out of the box (imported boxes have class-typical sizes) does not show it either. Open
/// doors are not drawn; the held object and its contents are not drawn (FILM masks the held object
/// out of depth anyway).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <film/config.hpp>
#include <film/core/errors.hpp>
#include <film/core/vocabulary.hpp>
#include <film/sim/scene.hpp>

FILM_BEGIN_NAMESPACE

namespace sim {

/// One box for the renderer, world frame, metres, with the instance id it renders as.
struct render_box {
  std::array<float, 3> lo{};   ///< minimum corner (x, y, z)
  std::array<float, 3> hi{};   ///< maximum corner
  std::int32_t instance = -1;  ///< instance id written into the instance image
};

/// Renderable geometry of a scene state: the boxes, plus the class and colour of every instance id.
/// Instance ids `0 … objects.size()−1` are the objects, then one per structure.
struct render_geometry {
  std::vector<render_box> boxes;                   ///< boxes to trace
  std::vector<class_id> instance_classes;          ///< class of each instance id (no_class for plain structures)
  std::vector<std::array<std::uint8_t, 3>> colors; ///< base RGB of each instance id
};

/// The camera pose: optical centre (world, metres), yaw (0 faces +z, 90 faces +x) and horizon
/// (degrees, > 0 looks down).
struct camera_pose {
  vec3 position;        ///< optical centre, metres
  int yaw_deg = 0;      ///< multiple of 90
  double horizon_deg = 0.0;  ///< pitch, degrees, looking down > 0
};

/// The camera pose of an agent: at (x, camera_height, z) with its yaw and horizon.
[[nodiscard]] inline camera_pose camera_of(const agent_state& a) noexcept {
  return {{a.x_m, a.camera_height_m, a.z_m}, a.yaw_deg, static_cast<double>(a.horizon_deg)};
}

/// The colour of a class: a fixed, well-spread palette (golden-ratio hue steps), identical everywhere.
[[nodiscard]] inline std::array<std::uint8_t, 3> class_color(class_id c) noexcept {
  const double h = std::fmod(0.13 + 0.6180339887498949 * static_cast<double>(c + 1), 1.0) * 6.0;
  const double s = 0.55 + 0.3 * static_cast<double>((c * 7) % 3) / 2.0;
  const double v = 0.95;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i % 6) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  const auto u8 = [](double x) { return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); };
  return {u8(r), u8(g), u8(b)};
}

/// The colour an object is drawn with: its class colour, lit up while toggled on (a lamp, a running
/// microwave or faucet) and darkened while dirty, so that these state changes are visible in RGB as
/// they are in AI2-THOR (FILM detects action success by pixel change, FILM_SPEC §5.6).
[[nodiscard]] inline std::array<std::uint8_t, 3> state_color(const scene_object& o) noexcept {
  std::array<std::uint8_t, 3> c = class_color(o.cls);
  for (auto& ch : c) {
    double v = ch;
    if (o.is_on) v = 60.0 + 0.8 * v;
    if (o.is_dirty) v *= 0.55;
    ch = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
  }
  return c;
}

namespace detail {
inline render_box to_render_box(const aabb& b, std::int32_t instance) noexcept {
  return {{static_cast<float>(b.lo.x), static_cast<float>(b.lo.y), static_cast<float>(b.lo.z)},
          {static_cast<float>(b.hi.x), static_cast<float>(b.hi.y), static_cast<float>(b.hi.z)},
          instance};
}
/// Appends the five panels of `b` without face `open` (panel thickness t metres).
inline void append_shell(std::vector<render_box>& out, const aabb& b, face open, std::int32_t instance) {
  const vec3 sz = b.size();
  const double t = std::min({0.02, sz.x / 4, sz.y / 4, sz.z / 4});
  const std::array<aabb, 6> panels{{
      {{b.hi.x - t, b.lo.y, b.lo.z}, b.hi},  // +x
      {b.lo, {b.lo.x + t, b.hi.y, b.hi.z}},  // -x
      {{b.lo.x, b.hi.y - t, b.lo.z}, b.hi},  // +y
      {b.lo, {b.hi.x, b.lo.y + t, b.hi.z}},  // -y
      {{b.lo.x, b.lo.y, b.hi.z - t}, b.hi},  // +z
      {b.lo, {b.hi.x, b.hi.y, b.lo.z + t}},  // -z
  }};
  for (std::size_t k = 0; k < 6; ++k)
    if (k != static_cast<std::size_t>(open)) out.push_back(to_render_box(panels[k], instance));
}
inline std::array<std::uint8_t, 3> structure_color(structure_kind k) noexcept {
  switch (k) {
    case structure_kind::wall: return {205, 198, 184};
    case structure_kind::floor: return {138, 106, 76};
    case structure_kind::ceiling: return {236, 236, 236};
    default: return {120, 120, 130};
  }
}
}  // namespace detail

/// Builds the renderable geometry of a scene's current state into `out` (reusing its capacity).
/// `draw_shut_in`: also draw the objects shut in closed receptacles (`scene::is_shut_in`), which
/// then show where their boxes stick out of the receptacle's (film::sim before the nineteenth
/// session; a see-through door).
inline void build_geometry(const scene& s, render_geometry& out, bool draw_shut_in = false) {
  out.boxes.clear();
  out.instance_classes.clear();
  out.colors.clear();
  for (std::size_t i = 0; i < s.objects.size(); ++i) {
    const scene_object& o = s.objects[i];
    out.instance_classes.push_back(o.cls);
    out.colors.push_back(state_color(o));
    if (!o.active || (s.agent.held >= 0 && s.is_carried(static_cast<std::int32_t>(i)))) continue;
    if (!draw_shut_in && o.parent >= 0 && s.is_shut_in(static_cast<std::int32_t>(i))) continue;  // also where it sticks out
    const auto id = static_cast<std::int32_t>(i);
    if (o.holds == holding::inside && (!o.openable || o.is_open))
      detail::append_shell(out.boxes, o.box, o.opening, id);
    else
      out.boxes.push_back(detail::to_render_box(o.box, id));
  }
  for (std::size_t k = 0; k < s.structures.size(); ++k) {
    const structure& st = s.structures[k];
    const auto id = static_cast<std::int32_t>(s.objects.size() + k);
    out.instance_classes.push_back(st.cls);
    out.colors.push_back(st.cls != no_class ? class_color(st.cls) : detail::structure_color(st.kind));
    out.boxes.push_back(detail::to_render_box(st.box, id));
  }
}

/// The renderable geometry of a scene's current state.
[[nodiscard]] inline render_geometry build_geometry(const scene& s) {
  render_geometry g;
  build_geometry(s, g);
  return g;
}

/// Caller-owned output buffers of one frame, each H·W row-major (rgb: H·W·3). Null pointers are
/// skipped, except `depth_m` and `instance`, which are required.
struct frame_buffers {
  float* depth_m = nullptr;          ///< planar depth, metres; NaN where the ray hits nothing
  std::int32_t* instance = nullptr;  ///< instance id, −1 where nothing is hit
  std::int32_t* category = nullptr;  ///< class id of the hit instance, −1 where none (optional)
  std::uint8_t* rgb = nullptr;       ///< flat-shaded colour, R,G,B (optional)
};

/// Per-pixel ray caster with a per-frame screen-space grid (see the file comment).
/// Owns its workspace: after the first frame of a given geometry size, `render()` allocates nothing.
/// Not thread-safe (one renderer per thread).
class renderer {
 public:
  /// Edge of a screen tile, pixels.
  static constexpr std::size_t tile_px = 16;
  /// Rays hit boxes only beyond this planar depth, metres.
  static constexpr float near_m = 1e-3f;

  /// @param cam the camera (W, H > 0, hfov in (0, 180)). @throws std::invalid_argument otherwise.
  explicit renderer(const camera_spec& cam = {}) : cam_(cam) {
    film::detail::require(cam.width_px > 0 && cam.height_px > 0, "film::sim::renderer::renderer(): camera size ",
                          cam.width_px, " x ", cam.height_px, " must be > 0");
    film::detail::require(cam.hfov_deg > 0.0 && cam.hfov_deg < 180.0,
                          "film::sim::renderer::renderer(): hfov_deg ", cam.hfov_deg, " must be in (0, 180)");
    w_ = cam.width_px;
    h_ = cam.height_px;
    f_ = (static_cast<double>(w_) / 2.0) / std::tan(cam.hfov_deg * 3.14159265358979323846 / 360.0);
    cx_ = (static_cast<double>(w_) - 1.0) / 2.0;
    cy_ = (static_cast<double>(h_) - 1.0) / 2.0;
    tiles_x_ = (w_ + tile_px - 1) / tile_px;
    tiles_y_ = (h_ + tile_px - 1) / tile_px;
    const std::size_t n = w_ * h_;
    inv_x_.resize(n);
    inv_y_.resize(n);
    inv_z_.resize(n);
    axis_.resize(n);
    tile_start_.resize(tiles_x_ * tiles_y_ + 1);
  }

  /// The camera this renderer was made for.
  [[nodiscard]] const camera_spec& camera() const noexcept { return cam_; }
  /// Focal length, pixels (both axes).
  [[nodiscard]] double focal_px() const noexcept { return f_; }

  /// The world-frame direction of the ray through pixel (row, col), scaled so that its component
  /// along the optical axis is 1 (so the ray parameter is the planar depth).
  [[nodiscard]] vec3 ray_direction(const camera_pose& pose, double row, double col) const noexcept {
    const basis b = basis_of(pose);
    const double u = (col - cx_) / f_, v = (cy_ - row) / f_;
    return {b.f[0] + u * b.r[0] + v * b.u[0], b.f[1] + u * b.r[1] + v * b.u[1], b.f[2] + u * b.r[2] + v * b.u[2]};
  }

  /// Renders `geo` from `pose` into `out`.
  /// @param geo geometry from build_geometry (its instance_classes/colors must cover every box's instance).
  /// @param pose the camera pose; yaw must be a multiple of 90.
  /// @param out buffers of H·W (rgb H·W·3) elements.
  /// @throws std::invalid_argument when a required buffer is null or the yaw is not a multiple of 90.
  void render(const render_geometry& geo, const camera_pose& pose, const frame_buffers& out) {
    film::detail::require(out.depth_m != nullptr && out.instance != nullptr,
                          "film::sim::renderer::render(): depth_m and instance buffers are required");
    film::detail::require(((pose.yaw_deg % 90) + 90) % 90 == 0, "film::sim::renderer::render(): yaw_deg ", pose.yaw_deg,
                          " is not a multiple of 90");
    const basis b = basis_of(pose);
    prepare_rays(b);
    bin_boxes(geo.boxes, b, pose.position);
    trace(out);
    shade(geo, out);
  }

 private:
  struct basis {
    std::array<double, 3> f, r, u;  // optical axis, right, up (world)
  };
  struct binned {
    float rlo[3], rhi[3];  // box corners relative to the camera
    float zmin;            // nearest planar depth of the box (clipped), metres
    std::int32_t instance;
  };

  [[nodiscard]] static basis basis_of(const camera_pose& p) noexcept {
    const int y = ((p.yaw_deg % 360) + 360) % 360;
    const double sy = y == 90 ? 1.0 : (y == 270 ? -1.0 : 0.0);
    const double cy = y == 0 ? 1.0 : (y == 180 ? -1.0 : 0.0);
    const double h = p.horizon_deg * 3.14159265358979323846 / 180.0;
    const double sh = std::sin(h), ch = std::cos(h);
    return {{ch * sy, -sh, ch * cy}, {cy, 0.0, -sy}, {sh * sy, ch, sh * cy}};
  }

  /// Inverse ray directions per pixel. Because the yaw is a multiple of 90° and the camera only
  /// pitches, each world component of a ray depends on the row alone or on the column alone, so
  /// only H + W divisions are needed per axis.
  void prepare_rays(const basis& b) {
    const auto safe_inv = [](double d) {
      if (std::abs(d) < 1e-9) d = d < 0 ? -1e-9 : 1e-9;
      return static_cast<float>(1.0 / d);
    };
    row_inv_.resize(3 * h_);
    col_inv_.resize(3 * w_);
    for (std::size_t a = 0; a < 3; ++a) {
      for (std::size_t row = 0; row < h_; ++row) {
        const double v = (cy_ - static_cast<double>(row)) / f_;
        row_inv_[a * h_ + row] = safe_inv(b.f[a] + v * b.u[a]);
      }
      for (std::size_t col = 0; col < w_; ++col) {
        const double u = (static_cast<double>(col) - cx_) / f_;
        col_inv_[a * w_ + col] = safe_inv(u * b.r[a]);
      }
    }
    // Per axis: r_a == 0 → the component is f_a + v·up_a (row only); else f_a = up_a = 0 and it is u·r_a.
    std::array<float*, 3> dst{inv_x_.data(), inv_y_.data(), inv_z_.data()};
    for (std::size_t a = 0; a < 3; ++a) {
      const bool by_col = b.r[a] != 0.0;
      for (std::size_t row = 0; row < h_; ++row) {
        float* FILM_RESTRICT out = dst[a] + row * w_;
        if (by_col) {
          std::copy(col_inv_.begin() + static_cast<std::ptrdiff_t>(a * w_),
                    col_inv_.begin() + static_cast<std::ptrdiff_t>((a + 1) * w_), out);
        } else {
          std::fill(out, out + w_, row_inv_[a * h_ + row]);
        }
      }
    }
  }

  /// Projects every box (clipped to the near plane) to a pixel rectangle and bins it into tiles.
  void bin_boxes(const std::vector<render_box>& boxes, const basis& b, const vec3& o) {
    binned_.clear();
    rects_.clear();
    const double near = static_cast<double>(near_m);
    for (const render_box& bx : boxes) {
      std::array<std::array<double, 3>, 8> cam;  // (right, up, depth)
      for (int k = 0; k < 8; ++k) {
        const double p[3] = {(k & 1 ? bx.hi[0] : bx.lo[0]) - o.x, (k & 2 ? bx.hi[1] : bx.lo[1]) - o.y,
                             (k & 4 ? bx.hi[2] : bx.lo[2]) - o.z};
        cam[static_cast<std::size_t>(k)] = {p[0] * b.r[0] + p[1] * b.r[1] + p[2] * b.r[2],
                                            p[0] * b.u[0] + p[1] * b.u[1] + p[2] * b.u[2],
                                            p[0] * b.f[0] + p[1] * b.f[1] + p[2] * b.f[2]};
      }
      double c0 = std::numeric_limits<double>::infinity(), c1 = -c0, r0 = c0, r1 = -c0, zmin = c0, zmax = -c0;
      const auto add = [&](const std::array<double, 3>& q) {
        const double z = std::max(q[2], near);
        const double col = cx_ + f_ * q[0] / z, row = cy_ - f_ * q[1] / z;
        c0 = std::min(c0, col), c1 = std::max(c1, col), r0 = std::min(r0, row), r1 = std::max(r1, row);
        zmin = std::min(zmin, q[2]);
      };
      for (const auto& q : cam) {
        zmax = std::max(zmax, q[2]);
        if (q[2] >= near) add(q);
      }
      if (zmax < near) continue;  // entirely behind the camera
      // Edges crossing the near plane contribute their crossing point (clipping a convex polytope).
      for (int k = 0; k < 8; ++k)
        for (int axis = 1; axis < 8; axis <<= 1) {
          if (k & axis) continue;
          const auto& p = cam[static_cast<std::size_t>(k)];
          const auto& q = cam[static_cast<std::size_t>(k | axis)];
          if ((p[2] < near) == (q[2] < near)) continue;
          const double t = (near - p[2]) / (q[2] - p[2]);
          add({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1]), near});
        }
      // Conservative pixel range: pixel centres within the projected rectangle (1 px margin).
      const double lo_c = std::max(std::floor(c0) - 1.0, 0.0), hi_c = std::min(std::ceil(c1) + 1.0, static_cast<double>(w_) - 1.0);
      const double lo_r = std::max(std::floor(r0) - 1.0, 0.0), hi_r = std::min(std::ceil(r1) + 1.0, static_cast<double>(h_) - 1.0);
      if (lo_c > hi_c || lo_r > hi_r) continue;
      binned bb{};
      for (int a = 0; a < 3; ++a) {
        const double oa = a == 0 ? o.x : (a == 1 ? o.y : o.z);
        bb.rlo[a] = static_cast<float>(bx.lo[static_cast<std::size_t>(a)] - oa);
        bb.rhi[a] = static_cast<float>(bx.hi[static_cast<std::size_t>(a)] - oa);
      }
      bb.zmin = static_cast<float>(std::max(zmin, 0.0)) * 0.999f;
      bb.instance = bx.instance;
      binned_.push_back(bb);
      const auto tile = [](double px) { return static_cast<std::uint32_t>(static_cast<std::size_t>(px) / tile_px); };
      rects_.push_back({tile(lo_c), tile(hi_c), tile(lo_r), tile(hi_r)});
    }
    // Counting sort into tiles (CSR), then sort each tile by zmin.
    std::fill(tile_start_.begin(), tile_start_.end(), 0u);
    for (const auto& rc : rects_)
      for (std::uint32_t ty = rc[2]; ty <= rc[3]; ++ty)
        for (std::uint32_t tx = rc[0]; tx <= rc[1]; ++tx) ++tile_start_[ty * tiles_x_ + tx + 1];
    for (std::size_t t = 1; t < tile_start_.size(); ++t) tile_start_[t] += tile_start_[t - 1];
    tile_items_.resize(tile_start_.back());
    tile_fill_.assign(tile_start_.begin(), tile_start_.end() - 1);
    for (std::size_t i = 0; i < rects_.size(); ++i) {
      const auto& rc = rects_[i];
      for (std::uint32_t ty = rc[2]; ty <= rc[3]; ++ty)
        for (std::uint32_t tx = rc[0]; tx <= rc[1]; ++tx) tile_items_[tile_fill_[ty * tiles_x_ + tx]++] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t t = 0; t + 1 < tile_start_.size(); ++t)
      std::sort(tile_items_.begin() + tile_start_[t], tile_items_.begin() + tile_start_[t + 1],
                [this](std::uint32_t a, std::uint32_t c) { return binned_[a].zmin < binned_[c].zmin; });
  }

  void trace(const frame_buffers& out) {
    const float inf = std::numeric_limits<float>::infinity();
    float* FILM_RESTRICT depth = out.depth_m;
    std::int32_t* FILM_RESTRICT inst = out.instance;
    std::uint8_t* FILM_RESTRICT axis = axis_.data();
    for (std::size_t ty = 0; ty < tiles_y_; ++ty) {
      const std::size_t r0 = ty * tile_px, r1 = std::min(r0 + tile_px, h_);
      for (std::size_t tx = 0; tx < tiles_x_; ++tx) {
        const std::size_t c0 = tx * tile_px, c1 = std::min(c0 + tile_px, w_);
        for (std::size_t r = r0; r < r1; ++r)
          for (std::size_t c = c0; c < c1; ++c) {
            depth[r * w_ + c] = inf;
            inst[r * w_ + c] = -1;
          }
        const std::size_t t = ty * tiles_x_ + tx;
        float far = inf;  // largest current depth over the tile
        for (std::uint32_t k = tile_start_[t]; k < tile_start_[t + 1]; ++k) {
          const binned& bb = binned_[tile_items_[k]];
          if (bb.zmin >= far) break;
          const float lx = bb.rlo[0], ly = bb.rlo[1], lz = bb.rlo[2], hx = bb.rhi[0], hy = bb.rhi[1], hz = bb.rhi[2];
          const std::int32_t id = bb.instance;
          float tile_far = 0.0f;
          for (std::size_t r = r0; r < r1; ++r) {
            const std::size_t base = r * w_;
            const float* FILM_RESTRICT ix = inv_x_.data() + base;
            const float* FILM_RESTRICT iy = inv_y_.data() + base;
            const float* FILM_RESTRICT iz = inv_z_.data() + base;
            float* FILM_RESTRICT d = depth + base;
            std::int32_t* FILM_RESTRICT in = inst + base;
            std::uint8_t* FILM_RESTRICT ax = axis + base;
            for (std::size_t c = c0; c < c1; ++c) {
              const float ax0 = lx * ix[c], ax1 = hx * ix[c];
              const float ay0 = ly * iy[c], ay1 = hy * iy[c];
              const float az0 = lz * iz[c], az1 = hz * iz[c];
              const float nx = std::min(ax0, ax1), fx = std::max(ax0, ax1);
              const float ny = std::min(ay0, ay1), fy = std::max(ay0, ay1);
              const float nz = std::min(az0, az1), fz = std::max(az0, az1);
              const float tn = std::max(nx, std::max(ny, nz));
              const float tf = std::min(fx, std::min(fy, fz));
              const bool hit = tn <= tf && tn > near_m && tn < d[c];
              const std::uint8_t a = nx >= ny && nx >= nz ? 0 : (ny >= nz ? 1 : 2);
              d[c] = hit ? tn : d[c];
              in[c] = hit ? id : in[c];
              ax[c] = hit ? a : ax[c];
              tile_far = std::max(tile_far, d[c]);
            }
          }
          far = tile_far;
        }
      }
    }
  }

  void shade(const render_geometry& geo, const frame_buffers& out) {
    const std::size_t n = w_ * h_;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::size_t ninst = geo.instance_classes.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t id = out.instance[i];
      if (id < 0) out.depth_m[i] = nan;
      if (out.category != nullptr)
        out.category[i] = id >= 0 && static_cast<std::size_t>(id) < ninst ? geo.instance_classes[static_cast<std::size_t>(id)] : -1;
    }
    if (out.rgb == nullptr) return;
    // Face brightness: the face hit is the entry face on axis_ (x, y, z) with the sign opposite to the ray.
    for (std::size_t row = 0; row < h_; ++row)
      for (std::size_t col = 0; col < w_; ++col) {
        const std::size_t i = row * w_ + col;
        const std::int32_t id = out.instance[i];
        std::uint8_t* px = out.rgb + 3 * i;
        if (id < 0 || static_cast<std::size_t>(id) >= geo.colors.size()) {
          px[0] = px[1] = px[2] = 0;
          continue;
        }
        float light = 0.0f;
        switch (axis_[i]) {
          case 0: light = inv_x_[i] < 0 ? 0.80f : 0.72f; break;   // +x / −x face
          case 1: light = inv_y_[i] < 0 ? 1.00f : 0.50f; break;   // top / bottom
          default: light = inv_z_[i] < 0 ? 0.66f : 0.88f; break;  // +z / −z face
        }
        light *= 1.0f / (1.0f + 0.04f * out.depth_m[i]);
        const auto& base = geo.colors[static_cast<std::size_t>(id)];
        for (int ch = 0; ch < 3; ++ch)
          px[ch] = static_cast<std::uint8_t>(std::min(255.0f, static_cast<float>(base[static_cast<std::size_t>(ch)]) * light + 0.5f));
      }
  }

  camera_spec cam_;
  std::size_t w_ = 0, h_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  double f_ = 0.0, cx_ = 0.0, cy_ = 0.0;
  std::vector<float> inv_x_, inv_y_, inv_z_, row_inv_, col_inv_;
  std::vector<std::uint8_t> axis_;
  std::vector<binned> binned_;
  std::vector<std::array<std::uint32_t, 4>> rects_;
  std::vector<std::uint32_t> tile_start_, tile_fill_, tile_items_;
};

}  // namespace sim

FILM_END_NAMESPACE

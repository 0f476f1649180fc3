#include "botlab/slam/sensor_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

// SSE2 and AVX2 kernels for the likelihood sum where the compiler targets x86-64 (GCC, Clang);
// elsewhere the plain loop.
#if (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__) && defined(__GNUC__)
#define BOTLAB_SLAM_X86_KERNELS 1
#include <immintrin.h>
#else
#define BOTLAB_SLAM_X86_KERNELS 0
#endif

namespace botlab::slam {

void SensorModelOptions::check() const {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("sensor model: ") + what);
  };
  require(sigma_hit_m > 0.0 && std::isfinite(sigma_hit_m), "sigma_hit_m must be positive");
  require(z_hit >= 0.0 && z_random >= 0.0 && z_hit + z_random > 0.0 && std::isfinite(z_hit + z_random),
          "z_hit and z_random must be >= 0, not both 0");
  require(z_max_m > 0.0 && std::isfinite(z_max_m), "z_max_m must be positive");
  require(max_distance_m > 0.0 && std::isfinite(max_distance_m), "max_distance_m must be positive");
  require(occupied_min_log_odds >= 1 && occupied_min_log_odds <= 127, "occupied_min_log_odds must be in 1..127");
  require(ray_stride >= 1, "ray_stride must be >= 1");
  require(log_likelihood_scale > 0.0 && std::isfinite(log_likelihood_scale), "log_likelihood_scale must be positive");
}

namespace {

double endpoint_log_likelihood(const SensorModelOptions& o, double distance_m) {
  const double d = std::min(distance_m, o.max_distance_m);
  constexpr double kInvSqrtTwoPi = 0.398942280401432677940;
  const double gaussian = kInvSqrtTwoPi / o.sigma_hit_m * std::exp(-0.5 * d * d / (o.sigma_hit_m * o.sigma_hit_m));
  return std::log(o.z_hit * gaussian + o.z_random / o.z_max_m);
}

}  // namespace

LikelihoodField::LikelihoodField(const SensorModelOptions& options) : options_(options) {
  options_.check();
  far_ = endpoint_log_likelihood(options_, options_.max_distance_m);
}

void LikelihoodField::rebuild(const OccupancyGrid& map) {
  width_ = map.width();
  height_ = map.height();
  meters_per_cell_ = map.meters_per_cell();
  origin_ = map.origin();
  const double max_cells = options_.max_distance_m / meters_per_cell_;
  const auto max_k = static_cast<std::size_t>(std::floor(max_cells * max_cells));
  log_lik_by_k_.resize(max_k + 1);
  for (std::size_t k = 0; k <= max_k; ++k) {
    log_lik_by_k_[k] =
        static_cast<float>(endpoint_log_likelihood(options_, std::sqrt(static_cast<double>(k)) * meters_per_cell_));
  }
  // distanceTransform measures to the nearest zero pixel: obstacles are 0, the rest 1. The exact
  // transform gives sqrt(k) for integer squared distances k.
  const std::vector<CellOdds>& cells = map.cells();
  free_mask_.resize(cells.size());
  obstacle_cells_ = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    free_mask_[i] = cells[i] >= options_.occupied_min_log_odds ? 0 : 1;
    obstacle_cells_ += free_mask_[i] == 0;
  }
  has_obstacle_ = obstacle_cells_ > 0;
  centre_distance_m_.values.clear();  // kObservedFaces: computed when distance_at first needs it
  if (options_.field == LikelihoodFieldKind::kCellCentres) {
    corner_mask_.clear();
    const cv::Mat free_mask(height_, width_, CV_8UC1, free_mask_.data());
    cv::Mat centre_cells;
    cv::distanceTransform(free_mask, centre_cells, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    offset_ = 0.5;
    fill_tables(reinterpret_cast<const float*>(centre_cells.data), width_, height_, has_obstacle_);
    return;
  }
  // Corner (x, y) is the lower-left corner of cell (x, y).
  const int cols = width_ + 1, rows = height_ + 1;
  corner_mask_.assign(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), 1);
  bool has_face = false;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      if (!corner_on_face(map, x, y)) continue;
      corner_mask_[static_cast<std::size_t>(y) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(x)] = 0;
      has_face = true;
    }
  }
  const cv::Mat corner_mask(rows, cols, CV_8UC1, corner_mask_.data());
  cv::Mat corner_cells;
  cv::distanceTransform(corner_mask, corner_cells, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  offset_ = 1.0;
  fill_tables(reinterpret_cast<const float*>(corner_cells.data), cols, rows, has_face);
}

bool LikelihoodField::corner_on_face(const OccupancyGrid& map, int x, int y) const {
  const std::vector<CellOdds>& cells = map.cells();
  bool occupied = false, free = false;
  for (int cy = std::max(y - 1, 0); cy <= std::min(y, height_ - 1); ++cy) {
    for (int cx = std::max(x - 1, 0); cx <= std::min(x, width_ - 1); ++cx) {
      const CellOdds v =
          cells[static_cast<std::size_t>(cy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(cx)];
      occupied |= v >= options_.occupied_min_log_odds;
      free |= v < 0;
    }
  }
  return occupied && free;
}

// Per tile of the lattice (cols x rows samples), the box [x0, x1) x [y0, y1) of its changed samples.
struct LikelihoodField::DirtyTiles {
  struct Box {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // x1 == 0: the tile is clean
  };
  DirtyTiles(int cols_in, int rows_in)
      : cols(cols_in),
        rows(rows_in),
        tiles_x((cols_in + kUpdateTileCells - 1) / kUpdateTileCells),
        tiles_y((rows_in + kUpdateTileCells - 1) / kUpdateTileCells),
        boxes(static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y)) {}
  void mark(int x, int y) {
    Box& b = boxes[static_cast<std::size_t>(y / kUpdateTileCells) * static_cast<std::size_t>(tiles_x) +
                   static_cast<std::size_t>(x / kUpdateTileCells)];
    if (b.x1 == 0) {
      b = {x, y, x + 1, y + 1};
      ++count;
      return;
    }
    b = {std::min(b.x0, x), std::min(b.y0, y), std::max(b.x1, x + 1), std::max(b.y1, y + 1)};
  }
  int cols, rows, tiles_x, tiles_y;
  std::vector<Box> boxes;
  std::size_t count = 0;  // touched tiles
};

LikelihoodField::Update LikelihoodField::update(const OccupancyGrid& map, const std::vector<CellIndex>& changed) {
  const bool same_geometry = map.width() == width_ && map.height() == height_ &&
                             map.meters_per_cell() == meters_per_cell_ && map.origin().x == origin_.x &&
                             map.origin().y == origin_.y && width_ > 0;
  if (!same_geometry) {
    rebuild(map);
    return Update::kRebuilt;
  }
  const bool faces = options_.field == LikelihoodFieldKind::kObservedFaces;
  DirtyTiles dirty(faces ? width_ + 1 : width_, faces ? height_ + 1 : height_);
  const bool obstacles_changed = mark_changed_samples(map, changed, dirty);
  has_obstacle_ = obstacle_cells_ > 0;
  if (obstacles_changed) centre_distance_m_.values.clear();  // kObservedFaces: recomputed on use
  if (dirty.count == 0) return Update::kUnchanged;
  if (2 * dirty.count > dirty.boxes.size()) {
    rebuild(map);
    return Update::kRebuilt;
  }
  recompute_dirty_runs(dirty);
  return Update::kTiles;
}

bool LikelihoodField::mark_changed_samples(const OccupancyGrid& map, const std::vector<CellIndex>& changed,
                                           DirtyTiles& dirty) {
  const bool faces = options_.field == LikelihoodFieldKind::kObservedFaces;
  const std::vector<CellOdds>& cells = map.cells();
  bool obstacles_changed = false;
  for (const CellIndex& c : changed) {
    if (!map.contains(c)) continue;
    const std::size_t i =
        static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(c.x);
    const uint8_t not_obstacle = cells[i] >= options_.occupied_min_log_odds ? 0 : 1;
    if (not_obstacle != free_mask_[i]) {
      free_mask_[i] = not_obstacle;
      obstacle_cells_ = not_obstacle ? obstacle_cells_ - 1 : obstacle_cells_ + 1;
      obstacles_changed = true;
      if (!faces) dirty.mark(c.x, c.y);
    }
    if (!faces) continue;
    for (int y = c.y; y <= c.y + 1; ++y) {  // the cell's four corners
      for (int x = c.x; x <= c.x + 1; ++x) {
        const uint8_t off_face = corner_on_face(map, x, y) ? 0 : 1;
        uint8_t& m = corner_mask_[static_cast<std::size_t>(y) * static_cast<std::size_t>(dirty.cols) +
                                  static_cast<std::size_t>(x)];
        if (m == off_face) continue;
        m = off_face;
        dirty.mark(x, y);
      }
    }
  }
  return obstacles_changed;
}

void LikelihoodField::recompute_dirty_runs(const DirtyTiles& dirty) {
  // A changed sample moves the samples within R of it: each row run of touched tiles rewrites
  // the box of its changed samples grown by R (one transform for the run instead of one per
  // tile: the windows of neighbouring tiles overlap by 2R on each side).
  const int reach = static_cast<int>(std::ceil(options_.max_distance_m / meters_per_cell_)) + 1;  // R in samples
  const std::vector<uint8_t>& mask = options_.field == LikelihoodFieldKind::kObservedFaces ? corner_mask_ : free_mask_;
  using Box = DirtyTiles::Box;
  for (int ty = 0; ty < dirty.tiles_y; ++ty) {
    const Box* row = &dirty.boxes[static_cast<std::size_t>(ty) * static_cast<std::size_t>(dirty.tiles_x)];
    for (int tx = 0; tx < dirty.tiles_x;) {
      if (row[tx].x1 == 0) {
        ++tx;
        continue;
      }
      Box run = row[tx];
      for (++tx; tx < dirty.tiles_x && row[tx].x1 != 0; ++tx) {
        run = {std::min(run.x0, row[tx].x0), std::min(run.y0, row[tx].y0), std::max(run.x1, row[tx].x1),
               std::max(run.y1, row[tx].y1)};
      }
      recompute_samples(mask, dirty.cols, dirty.rows, std::max(run.x0 - reach, 0), std::max(run.y0 - reach, 0),
                        std::min(run.x1 + reach, dirty.cols), std::min(run.y1 + reach, dirty.rows));
    }
  }
}

void LikelihoodField::recompute_samples(const std::vector<uint8_t>& mask, int cols, int rows, int x0, int y0, int x1,
                                        int y1) {
  // A sample's clipped distance is decided by the sources within R of it: read the box grown by R.
  const int reach = static_cast<int>(std::ceil(options_.max_distance_m / meters_per_cell_)) + 1;
  const int sx0 = std::max(x0 - reach, 0), sy0 = std::max(y0 - reach, 0);
  const int sx1 = std::min(x1 + reach, cols), sy1 = std::min(y1 + reach, rows);
  const int sw = sx1 - sx0, sh = sy1 - sy0;
  window_.resize(static_cast<std::size_t>(sw) * static_cast<std::size_t>(sh));
  bool any_source = false;
  for (int y = 0; y < sh; ++y) {
    const uint8_t* src =
        &mask[static_cast<std::size_t>(sy0 + y) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(sx0)];
    std::copy(src, src + sw, &window_[static_cast<std::size_t>(y) * static_cast<std::size_t>(sw)]);
    any_source = any_source || std::find(src, src + sw, uint8_t{0}) != src + sw;
  }
  cv::Mat distances;
  if (any_source) {
    cv::distanceTransform(cv::Mat(sh, sw, CV_8UC1, window_.data()), distances, cv::DIST_L2, cv::DIST_MASK_PRECISE,
                          CV_32F);
  }
  write_cells(any_source ? reinterpret_cast<const float*>(distances.data) : nullptr, sx0, sy0, sw, x0, y0, x1, y1,
              any_source);
}

void LikelihoodField::write_cells(const float* d, int bx, int by, int stride, int x0, int y0, int x1, int y1,
                                  bool has_obstacle) {
  const double max_cells = options_.max_distance_m / meters_per_cell_;
  const std::size_t max_k = log_lik_by_k_.size() - 1;
  const auto pw = static_cast<std::size_t>(distance_m_.width);
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      const double d_cells =
          has_obstacle
              ? std::min(static_cast<double>(d[static_cast<std::size_t>(y - by) * static_cast<std::size_t>(stride) +
                                               static_cast<std::size_t>(x - bx)]),
                         max_cells + 1.0)
              : max_cells + 1.0;
      const auto k = static_cast<std::size_t>(std::lround(d_cells * d_cells));
      const std::size_t j = (static_cast<std::size_t>(y) + 1) * pw + static_cast<std::size_t>(x) + 1;
      distance_m_.values[j] = static_cast<float>(std::min(d_cells * meters_per_cell_, options_.max_distance_m));
      log_lik_.values[j] = k <= max_k ? log_lik_by_k_[k] : static_cast<float>(far_);
    }
  }
}

const LikelihoodField::PaddedTable& LikelihoodField::centre_distances() const {
  if (options_.field == LikelihoodFieldKind::kCellCentres) return distance_m_;
  if (!centre_distance_m_.values.empty()) return centre_distance_m_;
  // The mask is not written through: distanceTransform only reads its source.
  const cv::Mat free_mask(height_, width_, CV_8UC1, const_cast<uint8_t*>(free_mask_.data()));
  cv::Mat centre_cells;
  cv::distanceTransform(free_mask, centre_cells, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  const auto* centre = reinterpret_cast<const float*>(centre_cells.data);
  const std::size_t pw = static_cast<std::size_t>(width_) + 2;
  centre_distance_m_ = {
      std::vector<float>(pw * (static_cast<std::size_t>(height_) + 2), static_cast<float>(options_.max_distance_m)),
      options_.max_distance_m, width_ + 2, height_ + 2};
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const std::size_t i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
      const double d_m = has_obstacle_ ? static_cast<double>(centre[i]) * meters_per_cell_ : options_.max_distance_m;
      centre_distance_m_.values[(static_cast<std::size_t>(y) + 1) * pw + static_cast<std::size_t>(x) + 1] =
          static_cast<float>(std::min(d_m, options_.max_distance_m));
    }
  }
  return centre_distance_m_;
}

void LikelihoodField::fill_tables(const float* d, int cols, int rows, bool has_obstacle) {
  const int pw = cols + 2, ph = rows + 2;
  const std::size_t padded = static_cast<std::size_t>(pw) * static_cast<std::size_t>(ph);
  distance_m_ = {std::vector<float>(padded, static_cast<float>(options_.max_distance_m)), options_.max_distance_m, pw,
                 ph};
  log_lik_ = {std::vector<float>(padded, static_cast<float>(far_)), far_, pw, ph};
  write_cells(d, 0, 0, cols, 0, 0, cols, rows, has_obstacle);
}

double LikelihoodField::lookup(const PaddedTable& table, double u, double v) const {
  const int pw = table.width;
  if (!options_.bilinear) {  // the nearest sample
    const double cu = std::floor(u + 0.5), cv = std::floor(v + 0.5);
    if (!(cu >= 0.0 && cv >= 0.0 && cu < pw && cv < table.height)) return table.outside;
    return table.values[static_cast<std::size_t>(cv) * static_cast<std::size_t>(pw) + static_cast<std::size_t>(cu)];
  }
  if (!(u >= 0.0 && v >= 0.0 && u < pw - 1 && v < table.height - 1)) return table.outside;  // also NaN
  const int x0 = static_cast<int>(u), y0 = static_cast<int>(v);
  const double ax = u - x0, ay = v - y0;
  const float* c =
      &table.values[static_cast<std::size_t>(y0) * static_cast<std::size_t>(pw) + static_cast<std::size_t>(x0)];
  return (1.0 - ay) * ((1.0 - ax) * c[0] + ax * c[1]) + ay * ((1.0 - ax) * c[pw] + ax * c[pw + 1]);
}

double LikelihoodField::lookup(const PaddedTable& table, double offset, Point2 world) const {
  return lookup(table, (world.x - origin_.x) / meters_per_cell_ + offset,
                (world.y - origin_.y) / meters_per_cell_ + offset);
}

double LikelihoodField::log_likelihood_at(Point2 world) const {
  return width_ == 0 ? far_ : lookup(log_lik_, offset_, world);
}

double LikelihoodField::interpolated_distance_m(Point2 world) const {
  return width_ == 0 ? options_.max_distance_m : lookup(distance_m_, offset_, world);
}

double LikelihoodField::distance_at(Point2 world) const {
  const CellIndex c = GridFrame{origin_, meters_per_cell_}.world_to_cell(world);
  if (!(c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_)) return options_.max_distance_m;
  return centre_distances().values[(static_cast<std::size_t>(c.y) + 1) * static_cast<std::size_t>(width_ + 2) +
                                   static_cast<std::size_t>(c.x) + 1];
}

#if BOTLAB_SLAM_X86_KERNELS
namespace {

// Whether this CPU runs the AVX2 kernels (asked once).
bool cpu_has_avx2() {
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  return has_avx2;
}

// The vector kernels of LikelihoodField::sum_log_likelihood: several endpoints per step in the
// lanes of SSE2 (2) or AVX2 (4) doubles, each lane doing the same IEEE operations in the same
// order as LikelihoodField::lookup (bilinear) does for one endpoint, so each term has the same
// bits; the range test is a mask (no branch; outside endpoints read sample 0 and take the
// outside value), the two samples of a table row come from one 8-byte load, and the terms are
// added to `sum` one at a time in endpoint order, as the plain loop adds them. No FMA: a fused
// multiply-add rounds once where the plain loop rounds twice.
struct KernelTable {
  const float* values;
  int width;  // padded
  int height;
  double outside;
};

// sum + the terms of endpoints `next` on, two at a time; `next` becomes the first not summed.
// (The sum is a local, not the reference: a store through it could alias the tables, so the
// compiler would keep it in memory.)
double sum_sse2(const KernelTable& t, const Point2* points, std::size_t& next, std::size_t count, double u0, double v0,
                double c, double s, double sum) {
  const __m128d vc = _mm_set1_pd(c), vs = _mm_set1_pd(s), vu0 = _mm_set1_pd(u0), vv0 = _mm_set1_pd(v0);
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0), outside = _mm_set1_pd(t.outside);
  const __m128d u_end = _mm_set1_pd(t.width - 1), v_end = _mm_set1_pd(t.height - 1);
  const __m128d row = _mm_set1_pd(t.width);
  std::size_t i = next;
  for (; i + 2 <= count; i += 2) {
    const double* xy = &points[i].x;  // Point2 is two doubles: x0 y0 x1 y1
    const __m128d p0 = _mm_loadu_pd(xy), p1 = _mm_loadu_pd(xy + 2);
    const __m128d px = _mm_unpacklo_pd(p0, p1), py = _mm_unpackhi_pd(p0, p1);
    const __m128d u = _mm_sub_pd(_mm_add_pd(vu0, _mm_mul_pd(vc, px)), _mm_mul_pd(vs, py));
    const __m128d v = _mm_add_pd(_mm_add_pd(vv0, _mm_mul_pd(vs, px)), _mm_mul_pd(vc, py));
    const __m128d inside = _mm_and_pd(_mm_and_pd(_mm_cmpge_pd(u, zero), _mm_cmpge_pd(v, zero)),
                                      _mm_and_pd(_mm_cmplt_pd(u, u_end), _mm_cmplt_pd(v, v_end)));
    const __m128d uc = _mm_and_pd(inside, u), vcl = _mm_and_pd(inside, v);
    const __m128d x0 = _mm_cvtepi32_pd(_mm_cvttpd_epi32(uc)), y0 = _mm_cvtepi32_pd(_mm_cvttpd_epi32(vcl));
    const __m128d ax = _mm_sub_pd(uc, x0), ay = _mm_sub_pd(vcl, y0);
    const __m128i index = _mm_cvttpd_epi32(_mm_add_pd(_mm_mul_pd(y0, row), x0));  // exact integers
    const float* a = t.values + _mm_cvtsi128_si32(index);
    const float* b = t.values + _mm_cvtsi128_si32(_mm_shuffle_epi32(index, 1));
    const auto pair = [](const float* q) {
      return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(q)));
    };
    const __m128 top = _mm_unpacklo_ps(pair(a), pair(b));  // a00 b00 a01 b01
    const __m128 bottom = _mm_unpacklo_ps(pair(a + t.width), pair(b + t.width));
    const __m128d c00 = _mm_cvtps_pd(top), c01 = _mm_cvtps_pd(_mm_movehl_ps(top, top));
    const __m128d c10 = _mm_cvtps_pd(bottom), c11 = _mm_cvtps_pd(_mm_movehl_ps(bottom, bottom));
    const __m128d bx = _mm_sub_pd(one, ax), by = _mm_sub_pd(one, ay);
    const __m128d upper = _mm_add_pd(_mm_mul_pd(bx, c00), _mm_mul_pd(ax, c01));
    const __m128d lower = _mm_add_pd(_mm_mul_pd(bx, c10), _mm_mul_pd(ax, c11));
    const __m128d value = _mm_add_pd(_mm_mul_pd(by, upper), _mm_mul_pd(ay, lower));
    const __m128d term = _mm_or_pd(_mm_and_pd(inside, value), _mm_andnot_pd(inside, outside));
    sum += _mm_cvtsd_f64(term);
    sum += _mm_cvtsd_f64(_mm_unpackhi_pd(term, term));
  }
  next = i;
  return sum;
}

// The same from endpoint `next` on, four at a time (the CPU must have AVX2: the caller checks),
// in blocks of up to 64 endpoints and two passes: the first turns each endpoint into its sample
// index, fractions and inside mask, the second loads, interpolates and sums. One pass per group
// made a chain of ~90 cycles from an endpoint to its term, of which the reorder window held
// about three: the passes' short independent chains run ~1.4x faster (same bits).
// The doubles come first: each array starts on a 32-byte boundary, as the aligned AVX loads and
// stores need (with the indices first they sat at offset 16: UBSan's misaligned-store finding).
struct alignas(32) PreparedGroup {
  double ax[4];
  double ay[4];
  double inside[4];  // all-ones or zero bits
  int32_t index[4];
};
static_assert(offsetof(PreparedGroup, ax) % 32 == 0 && offsetof(PreparedGroup, ay) % 32 == 0 &&
                  offsetof(PreparedGroup, inside) % 32 == 0,
              "AVX arrays must be 32-byte aligned");

__attribute__((target("avx2"))) double sum_avx2(const KernelTable& t, const Point2* points, std::size_t& next,
                                                std::size_t count, double u0, double v0, double c, double s,
                                                double sum) {
  const __m256d vc = _mm256_set1_pd(c), vs = _mm256_set1_pd(s), vu0 = _mm256_set1_pd(u0), vv0 = _mm256_set1_pd(v0);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), outside = _mm256_set1_pd(t.outside);
  const __m256d u_end = _mm256_set1_pd(t.width - 1), v_end = _mm256_set1_pd(t.height - 1);
  const __m256d row = _mm256_set1_pd(t.width);
  constexpr std::size_t kGroups = 16;  // 64 endpoints per block
  PreparedGroup block[kGroups];
  std::size_t i = next;
  while (i + 4 <= count) {
    const std::size_t groups = std::min(kGroups, (count - i) / 4);
    for (std::size_t g = 0; g < groups; ++g) {
      const double* xy = &points[i + 4 * g].x;
      const __m256d p01 = _mm256_loadu_pd(xy), p23 = _mm256_loadu_pd(xy + 4);                // x0 y0 x1 y1, x2 y2 x3 y3
      const __m256d even = _mm256_permute2f128_pd(p01, p23, 0x20);                           // x0 y0 x2 y2
      const __m256d odd = _mm256_permute2f128_pd(p01, p23, 0x31);                            // x1 y1 x3 y3
      const __m256d px = _mm256_unpacklo_pd(even, odd), py = _mm256_unpackhi_pd(even, odd);  // x0 x1 x2 x3
      const __m256d u = _mm256_sub_pd(_mm256_add_pd(vu0, _mm256_mul_pd(vc, px)), _mm256_mul_pd(vs, py));
      const __m256d v = _mm256_add_pd(_mm256_add_pd(vv0, _mm256_mul_pd(vs, px)), _mm256_mul_pd(vc, py));
      const __m256d inside =
          _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(u, zero, _CMP_GE_OQ), _mm256_cmp_pd(v, zero, _CMP_GE_OQ)),
                        _mm256_and_pd(_mm256_cmp_pd(u, u_end, _CMP_LT_OQ), _mm256_cmp_pd(v, v_end, _CMP_LT_OQ)));
      const __m256d uc = _mm256_and_pd(inside, u), vcl = _mm256_and_pd(inside, v);
      const __m256d x0 = _mm256_cvtepi32_pd(_mm256_cvttpd_epi32(uc)), y0 = _mm256_cvtepi32_pd(_mm256_cvttpd_epi32(vcl));
      PreparedGroup& q = block[g];
      _mm256_store_pd(q.ax, _mm256_sub_pd(uc, x0));
      _mm256_store_pd(q.ay, _mm256_sub_pd(vcl, y0));
      _mm256_store_pd(q.inside, inside);
      _mm_store_si128(reinterpret_cast<__m128i*>(q.index),
                      _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_mul_pd(y0, row), x0)));  // exact integers
    }
    for (std::size_t g = 0; g < groups; ++g) {
      const PreparedGroup& q = block[g];
      const float* a = t.values + q.index[0];
      const float* b = t.values + q.index[1];
      const float* e = t.values + q.index[2];
      const float* f = t.values + q.index[3];
      const auto pair = [](const float* p) {
        return _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
      };
      const __m128 top_ab = _mm_unpacklo_ps(pair(a), pair(b)), top_ef = _mm_unpacklo_ps(pair(e), pair(f));
      const __m128 bot_ab = _mm_unpacklo_ps(pair(a + t.width), pair(b + t.width));
      const __m128 bot_ef = _mm_unpacklo_ps(pair(e + t.width), pair(f + t.width));
      const __m256d c00 = _mm256_cvtps_pd(_mm_movelh_ps(top_ab, top_ef));  // a00 b00 e00 f00
      const __m256d c01 = _mm256_cvtps_pd(_mm_movehl_ps(top_ef, top_ab));  // a01 b01 e01 f01
      const __m256d c10 = _mm256_cvtps_pd(_mm_movelh_ps(bot_ab, bot_ef));
      const __m256d c11 = _mm256_cvtps_pd(_mm_movehl_ps(bot_ef, bot_ab));
      const __m256d ax = _mm256_load_pd(q.ax), ay = _mm256_load_pd(q.ay);
      const __m256d bx = _mm256_sub_pd(one, ax), by = _mm256_sub_pd(one, ay);
      const __m256d upper = _mm256_add_pd(_mm256_mul_pd(bx, c00), _mm256_mul_pd(ax, c01));
      const __m256d lower = _mm256_add_pd(_mm256_mul_pd(bx, c10), _mm256_mul_pd(ax, c11));
      const __m256d value = _mm256_add_pd(_mm256_mul_pd(by, upper), _mm256_mul_pd(ay, lower));
      const __m256d term = _mm256_blendv_pd(outside, value, _mm256_load_pd(q.inside));
      const __m128d low = _mm256_castpd256_pd128(term), high = _mm256_extractf128_pd(term, 1);
      sum += _mm_cvtsd_f64(low);
      sum += _mm_cvtsd_f64(_mm_unpackhi_pd(low, low));
      sum += _mm_cvtsd_f64(high);
      sum += _mm_cvtsd_f64(_mm_unpackhi_pd(high, high));
    }
    i += 4 * groups;
  }
  next = i;
  return sum;
}

}  // namespace
#endif

namespace {

// The bilinear weights of one endpoint's sample: fractions a, and b = 1 - a.
struct RowWeights {
  double ax, ay, bx, by;
};

// scores[k] += the bilinear term at column x0 + k * step of the rows top and bottom, for k in
// [0, count): the operations and their order of LikelihoodField::lookup (bilinear) for each term.
void add_row_shift_terms_plain(const float* top, const float* bottom, long x0, long step, const RowWeights& w,
                               double* scores, long count) {
  for (long k = 0; k < count; ++k) {
    const long x = x0 + k * step;
    scores[k] += w.by * (w.bx * top[x] + w.ax * top[x + 1]) + w.ay * (w.bx * bottom[x] + w.ax * bottom[x + 1]);
  }
}

#if BOTLAB_SLAM_X86_KERNELS
// The same for step 1, four columns at a time in AVX2 lanes (the CPU must have AVX2: the caller
// checks): each lane does the plain loop's IEEE operations in its order (no FMA), so each score
// gets the same bits.
__attribute__((target("avx2"))) void add_row_shift_terms_avx2(const float* top, const float* bottom, long x0, long step,
                                                              const RowWeights& w, double* scores, long count) {
  if (step != 1) {
    add_row_shift_terms_plain(top, bottom, x0, step, w, scores, count);
    return;
  }
  const __m256d ax = _mm256_set1_pd(w.ax), ay = _mm256_set1_pd(w.ay);
  const __m256d bx = _mm256_set1_pd(w.bx), by = _mm256_set1_pd(w.by);
  long k = 0;
  for (; k + 4 <= count; k += 4) {
    const long x = x0 + k;
    const __m256d c00 = _mm256_cvtps_pd(_mm_loadu_ps(top + x)), c01 = _mm256_cvtps_pd(_mm_loadu_ps(top + x + 1));
    const __m256d c10 = _mm256_cvtps_pd(_mm_loadu_ps(bottom + x));
    const __m256d c11 = _mm256_cvtps_pd(_mm_loadu_ps(bottom + x + 1));
    const __m256d upper = _mm256_add_pd(_mm256_mul_pd(bx, c00), _mm256_mul_pd(ax, c01));
    const __m256d lower = _mm256_add_pd(_mm256_mul_pd(bx, c10), _mm256_mul_pd(ax, c11));
    const __m256d term = _mm256_add_pd(_mm256_mul_pd(by, upper), _mm256_mul_pd(ay, lower));
    _mm256_storeu_pd(scores + k, _mm256_add_pd(_mm256_loadu_pd(scores + k), term));
  }
  if (k == count) return;
  // The last 1-3 columns in masked lanes (a masked lane neither reads nor writes memory; the
  // window's sides are odd, so nearly every row has such a tail).
  const long rest = count - k;
  const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3);
  const __m128i mask32 = _mm_cmplt_epi32(lanes, _mm_set1_epi32(static_cast<int>(rest)));
  const __m256i mask64 = _mm256_cvtepi32_epi64(mask32);
  const long x = x0 + k;
  const __m256d c00 = _mm256_cvtps_pd(_mm_maskload_ps(top + x, mask32));
  const __m256d c01 = _mm256_cvtps_pd(_mm_maskload_ps(top + x + 1, mask32));
  const __m256d c10 = _mm256_cvtps_pd(_mm_maskload_ps(bottom + x, mask32));
  const __m256d c11 = _mm256_cvtps_pd(_mm_maskload_ps(bottom + x + 1, mask32));
  const __m256d upper = _mm256_add_pd(_mm256_mul_pd(bx, c00), _mm256_mul_pd(ax, c01));
  const __m256d lower = _mm256_add_pd(_mm256_mul_pd(bx, c10), _mm256_mul_pd(ax, c11));
  const __m256d term = _mm256_add_pd(_mm256_mul_pd(by, upper), _mm256_mul_pd(ay, lower));
  _mm256_maskstore_pd(scores + k, mask64, _mm256_add_pd(_mm256_maskload_pd(scores + k, mask64), term));
}
#endif

using RowShiftTerms = void (*)(const float*, const float*, long, long, const RowWeights&, double*, long);

RowShiftTerms pick_row_shift_terms() {
#if BOTLAB_SLAM_X86_KERNELS
  if (cpu_has_avx2()) return add_row_shift_terms_avx2;
#endif
  return add_row_shift_terms_plain;
}

// Integer division rounding toward minus and plus infinity (d > 0).
long floor_div(long n, long d) { return n >= 0 ? n / d : -((-n + d - 1) / d); }
long ceil_div(long n, long d) { return n >= 0 ? (n + d - 1) / d : -((-n) / d); }

}  // namespace

double LikelihoodField::sum_log_likelihood(const std::vector<Point2>& endpoints, const Pose2& pose) const {
  if (width_ == 0) return far_ * static_cast<double>(endpoints.size());
  const double inv = 1.0 / meters_per_cell_;
  const double c = std::cos(pose.theta) * inv, s = std::sin(pose.theta) * inv;
  const double u0 = (pose.x - origin_.x) * inv + offset_, v0 = (pose.y - origin_.y) * inv + offset_;
  double sum = 0.0;
  std::size_t i = 0;
#if BOTLAB_SLAM_X86_KERNELS
  if (options_.bilinear && log_lik_.values.size() < (std::size_t{1} << 31)) {  // int32 indices
    const KernelTable t{log_lik_.values.data(), log_lik_.width, log_lik_.height, log_lik_.outside};
    if (cpu_has_avx2()) sum = sum_avx2(t, endpoints.data(), i, endpoints.size(), u0, v0, c, s, sum);
    sum = sum_sse2(t, endpoints.data(), i, endpoints.size(), u0, v0, c, s, sum);
  }
#endif
  return sum_log_likelihood_from(endpoints, i, sum, u0, v0, c, s);
}

double LikelihoodField::sum_log_likelihood_scalar(const std::vector<Point2>& endpoints, const Pose2& pose) const {
  if (width_ == 0) return far_ * static_cast<double>(endpoints.size());
  const double inv = 1.0 / meters_per_cell_;
  const double c = std::cos(pose.theta) * inv, s = std::sin(pose.theta) * inv;
  const double u0 = (pose.x - origin_.x) * inv + offset_, v0 = (pose.y - origin_.y) * inv + offset_;
  return sum_log_likelihood_from(endpoints, 0, 0.0, u0, v0, c, s);
}

double LikelihoodField::sum_log_likelihood_from(const std::vector<Point2>& endpoints, std::size_t first, double sum,
                                                double u0, double v0, double c, double s) const {
  for (std::size_t i = first; i < endpoints.size(); ++i) {
    const Point2& p = endpoints[i];
    sum += lookup(log_lik_, u0 + c * p.x - s * p.y, v0 + s * p.x + c * p.y);
  }
  return sum;
}

void LikelihoodField::sum_log_likelihood_shifts(const std::vector<Point2>& endpoints, const Pose2& centre, int half,
                                                int step_cells, std::vector<double>& scores) const {
  const int side = 2 * half + 1;
  scores.assign(static_cast<std::size_t>(side) * static_cast<std::size_t>(side), 0.0);
  if (width_ == 0 || !options_.bilinear) {  // no table, or nearest samples: one sum per pose
    const double step_m = step_cells * meters_per_cell_;
    for (int iy = -half; iy <= half; ++iy) {
      for (int ix = -half; ix <= half; ++ix) {
        scores[static_cast<std::size_t>((iy + half) * side + ix + half)] =
            sum_log_likelihood(endpoints, {centre.x + ix * step_m, centre.y + iy * step_m, centre.theta});
      }
    }
    return;
  }
  const double inv = 1.0 / meters_per_cell_;
  const double c = std::cos(centre.theta) * inv, s = std::sin(centre.theta) * inv;
  const double u0 = (centre.x - origin_.x) * inv + offset_, v0 = (centre.y - origin_.y) * inv + offset_;
  const PaddedTable& t = log_lik_;
  const long pw = t.width;
  const RowShiftTerms row_terms = pick_row_shift_terms();
  for (const Point2& p : endpoints) {
    const double u = u0 + c * p.x - s * p.y, v = v0 + s * p.x + c * p.y;
    if (!(std::abs(u) < 1e9 && std::abs(v) < 1e9)) {  // NaN or absurd: outside at every shift
      for (double& score : scores) score += t.outside;
      continue;
    }
    const double fu = std::floor(u), fv = std::floor(v);
    const double ax = u - fu, ay = v - fv;
    const RowWeights w{ax, ay, 1.0 - ax, 1.0 - ay};
    const long cu = static_cast<long>(fu), cv = static_cast<long>(fv);
    // The shifts whose sample column x = cu + ix * step lies in [0, pw - 1): ix in [lo, hi].
    const long step = step_cells;
    const long lo = std::max<long>(-half, ceil_div(-cu, step));
    const long hi = std::min<long>(half, floor_div(pw - 2 - cu, step));
    for (int iy = -half; iy <= half; ++iy) {
      double* row_scores = &scores[static_cast<std::size_t>((iy + half) * side)];
      const long y = cv + static_cast<long>(iy) * step_cells;
      if (y < 0 || y >= t.height - 1 || lo > hi) {
        for (int k = 0; k < side; ++k) row_scores[k] += t.outside;
        continue;
      }
      for (long ix = -half; ix < lo; ++ix) row_scores[ix + half] += t.outside;
      const float* top = &t.values[static_cast<std::size_t>(y * pw)];
      row_terms(top, top + pw, cu + lo * step, step, w, row_scores + (lo + half), hi - lo + 1);
      for (long ix = hi + 1; ix <= half; ++ix) row_scores[ix + half] += t.outside;
    }
  }
}

LikelihoodField::Lattice LikelihoodField::distance_lattice() const {
  return {distance_m_.values.data(), distance_m_.width, distance_m_.height, offset_,
          meters_per_cell_,          origin_,           distance_m_.outside};
}

SensorModel::SensorModel(SensorModelOptions options) : options_(options) { options_.check(); }

std::vector<Point2> SensorModel::select_endpoints(const ProjectedScan& scan) const {
  std::vector<Point2> endpoints;
  std::size_t hit_index = 0;
  for (const ScanRay& ray : scan.rays) {
    if (!ray.hit) continue;
    if (hit_index++ % static_cast<std::size_t>(options_.ray_stride) == 0) endpoints.push_back(ray.end);
  }
  return endpoints;
}

double SensorModel::log_weight(const LikelihoodField& field, const std::vector<Point2>& endpoints_robot,
                               const Pose2& pose) const {
  return options_.log_likelihood_scale * field.sum_log_likelihood(endpoints_robot, pose);
}

}  // namespace botlab::slam

#pragma once
/// Pictures of a finished run's stored particle snapshots (DATA/runs/RUN_ID/snapshots/*.json, listed in its
/// result.json), rendered on request through OSMesa and cached beside them as PNG files. One render thread
/// owns the OpenGL context, so pictures are drawn one at a time whichever HTTP thread asks.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>

#include "render/camera.hpp"
#include "render/color_map.hpp"
#include "render/cut.hpp"

namespace ballast::jobs {

/// Which snapshot: a stored label ("filled", "lift", "final", "t=1.5") or the one nearest a time (s).
using SnapshotChoice = std::variant<std::string, double>;

/// What picture of which snapshot.
struct SnapshotQuery {
  SnapshotChoice snapshot = std::string("final");
  render::NamedView view = render::NamedView::Front;
  render::ColorField color = render::ColorField::Size;
  int width = 800, height = 600;  ///< pixels, 1..render::kMaxPictureSide
  std::optional<render::Cut> cut;  ///< only this slab (render::PictureRequest::cut)
};

/// A picture and the snapshot it shows.
struct SnapshotPicture {
  std::string png;    ///< PNG bytes
  std::string label;  ///< the stored snapshot's label
  double time = 0.0;  ///< its simulated time, s
  bool cached = false;  ///< read from the cache rather than drawn now
};

/// The pictures of one data folder's runs.
class SnapshotPictures {
 public:
  /// Reads run folders under `data_dir`/runs. The render thread starts on the first picture drawn.
  explicit SnapshotPictures(std::string data_dir);
  ~SnapshotPictures();
  SnapshotPictures(const SnapshotPictures&) = delete;
  SnapshotPictures& operator=(const SnapshotPictures&) = delete;

  /// The picture `query` asks for of run `run_id`. Throws NotFound when the run has no result folder or no
  /// such snapshot (the message lists the ones it has), and render::RenderError when OpenGL is not to be had.
  SnapshotPicture picture(std::int64_t run_id, const SnapshotQuery& query);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ballast::jobs

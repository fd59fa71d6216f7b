#include "widgets/studio/keyframe_browser.h"

#include <QComboBox>
#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QPainter>
#include <QPixmap>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <span>

#include "engine/sensors/sensor_log.h"
#include "engine/vision/gist.h"
#include "engine/vision/gist_index.h"
#include "maps/hybrid_map.h"

namespace locstudio {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The colour image as a QImage (deep copy); null for what the studio cannot show.
QImage ToQImage(const Image& im) {
  if (im.type != PixelType::kU8 || (im.channels != 3 && im.channels != 1)) return {};
  const QImage view(im.data.data(), im.width, im.height, im.width * im.channels,
                    im.channels == 3 ? QImage::Format_RGB888 : QImage::Format_Grayscale8);
  return view.convertToFormat(QImage::Format_RGB32);
}

// The keypoints over the image: circles of their described size, with a
// tick along their orientation; green with a 3-D point, orange without.
int DrawKeypoints(const Keyframe& kf, QImage* image) {
  QPainter p(image);
  p.setRenderHint(QPainter::Antialiasing);
  const QColor with_point(40, 220, 90), without(255, 150, 30);
  int drawn = 0;
  for (std::size_t i = 0; i < kf.keypoints.size(); ++i) {
    const OrbKeypoint& k = kf.keypoints[i];
    const bool has_point = i < kf.points_map.size() && kf.points_map[i].has_value();
    p.setPen(QPen(has_point ? with_point : without, 1.5));
    const double r = std::clamp(0.25 * static_cast<double>(k.size_px), 3.0, 12.0);
    const QPointF c(static_cast<double>(k.x_px) + 0.5, static_cast<double>(k.y_px) + 0.5);
    p.drawEllipse(c, r, r);
    if (k.angle_deg >= 0.0f) {  // clockwise in the image: y down
      const double a = static_cast<double>(k.angle_deg) * kPi / 180.0;
      p.drawLine(c, c + QPointF(r * std::cos(a), r * std::sin(a)));
    }
    ++drawn;
  }
  return drawn;
}

QString PoseText(const Pose3& T) {
  const Pose2 p = T.ToPose2();
  return QObject::tr("x %1 m  y %2 m  yaw %3°")
      .arg(p.x(), 0, 'f', 2)
      .arg(p.y(), 0, 'f', 2)
      .arg(p.yaw() * 180.0 / kPi, 0, 'f', 1);
}

}  // namespace

GistPicture::GistPicture(QWidget* parent) : QWidget(parent) {
  setMinimumSize(160, 160);
  setSizePolicy(QSizePolicy::Preferred, QSizePolicy::Preferred);
}

void GistPicture::setGist(std::vector<float> gist) {
  gist_ = gist.size() == static_cast<std::size_t>(kGistSize) ? std::move(gist) : std::vector<float>{};
  update();
}

void GistPicture::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.fillRect(rect(), QColor(0x2b, 0x2b, 0x2b));
  const int side = std::min(width(), height());
  const double tile = side / static_cast<double>(kGistTiles);
  const QPointF origin((width() - side) / 2.0, (height() - side) / 2.0);
  p.setPen(QPen(QColor(90, 90, 90), 1));
  for (int i = 0; i <= kGistTiles; ++i) {
    p.drawLine(origin + QPointF(i * tile, 0), origin + QPointF(i * tile, side));
    p.drawLine(origin + QPointF(0, i * tile), origin + QPointF(side, i * tile));
  }
  if (gist_.empty()) return;
  // Channel means, and the largest of them (the spokes' scale).
  std::array<float, kGistFilters * kGistTiles * kGistTiles> mean{};
  float largest = 0.0f;
  for (int f = 0; f < kGistFilters; ++f) {
    for (int r = 0; r < kGistTiles; ++r) {
      for (int c = 0; c < kGistTiles; ++c) {
        float sum = 0.0f;
        for (int ch = 0; ch < kGistChannels; ++ch) sum += gist_[static_cast<std::size_t>(GistValueIndex(ch, f, r, c))];
        float& m = mean[static_cast<std::size_t>((f * kGistTiles + r) * kGistTiles + c)];
        m = sum / kGistChannels;
        largest = std::max(largest, m);
      }
    }
  }
  if (largest <= 0.0f) return;
  const GaborBank bank(64);  // orientations only; the size does not change them
  const std::array<QColor, 3> scale_color{QColor(255, 210, 80), QColor(90, 200, 255), QColor(240, 110, 200)};
  p.setRenderHint(QPainter::Antialiasing);
  for (int f = 0; f < kGistFilters; ++f) {
    const GaborFilter& g = bank.filter(f);
    // Structure runs along the crests, perpendicular to the wave direction
    // theta (counter-clockwise on screen, gabor_bank.h).
    const double a = g.orientation_rad + kPi / 2.0;
    const QPointF dir(std::cos(a), -std::sin(a));
    const double reach = 0.46 * tile * (1.0 - 0.22 * g.scale);  // finest scale outermost
    p.setPen(QPen(scale_color[static_cast<std::size_t>(g.scale)], 1.6, Qt::SolidLine, Qt::RoundCap));
    for (int r = 0; r < kGistTiles; ++r) {
      for (int c = 0; c < kGistTiles; ++c) {
        const double e = mean[static_cast<std::size_t>((f * kGistTiles + r) * kGistTiles + c)] / largest;
        const QPointF centre = origin + QPointF((c + 0.5) * tile, (r + 0.5) * tile);
        p.drawLine(centre - e * reach * dir, centre + e * reach * dir);
      }
    }
  }
}

KeyframeBrowser::KeyframeBrowser(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  summary_ = new QLabel(this);
  summary_->setWordWrap(true);
  layout->addWidget(summary_);

  auto* nav = new QHBoxLayout;
  prev_ = new QPushButton(tr("◀"), this);
  next_ = new QPushButton(tr("▶"), this);
  prev_->setToolTip(tr("Previous keyframe"));
  next_->setToolTip(tr("Next keyframe"));
  number_ = new QSpinBox(this);
  number_->setPrefix(tr("keyframe "));
  nav->addWidget(prev_);
  nav->addWidget(number_, 1);
  nav->addWidget(next_);
  layout->addLayout(nav);
  details_ = new QLabel(this);
  details_->setWordWrap(true);
  layout->addWidget(details_);

  auto* pictures = new QHBoxLayout;
  image_ = new QLabel(this);
  image_->setAlignment(Qt::AlignCenter);
  image_->setMinimumSize(200, 150);
  image_->setStyleSheet("background: #2b2b2b; color: #bbbbbb");
  gist_ = new GistPicture(this);
  gist_->setToolTip(
      tr("GIST: per tile, one spoke per Gabor filter along the structure it responds to; "
         "yellow, blue, pink: fine to coarse scale; length: energy (mean of R, G, B)"));
  pictures->addWidget(image_, 3);
  pictures->addWidget(gist_, 2);
  layout->addLayout(pictures, 1);

  auto* query = new QGridLayout;
  source_ = new QComboBox(this);
  source_->addItem(tr("Keyframe shown"));
  source_->addItem(tr("Camera at cursor"));
  top_n_ = new QSpinBox(this);
  top_n_->setRange(1, 50);
  top_n_->setValue(5);
  top_n_->setPrefix(tr("top "));
  find_ = new QPushButton(tr("Retrieve"), this);
  find_->setToolTip(tr("The keyframes whose GIST is nearest the query's (L2)"));
  query->addWidget(source_, 0, 0);
  query->addWidget(top_n_, 0, 1);
  query->addWidget(find_, 0, 2);
  layout->addLayout(query);
  query_status_ = new QLabel(this);
  query_status_->setWordWrap(true);
  layout->addWidget(query_status_);
  results_ = new QTableWidget(0, 4, this);
  results_->setHorizontalHeaderLabels({tr("#"), tr("keyframe"), tr("GIST dist."), tr("off (m)")});
  results_->verticalHeader()->hide();
  results_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  results_->setSelectionBehavior(QAbstractItemView::SelectRows);
  results_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  results_->setMinimumHeight(110);
  layout->addWidget(results_, 1);

  connect(number_, &QSpinBox::valueChanged, this, [this](int v) {
    if (v - 1 != selected_) select(v - 1);
  });
  connect(prev_, &QPushButton::clicked, this, [this] { select(std::max(0, selected_ - 1)); });
  connect(next_, &QPushButton::clicked, this, [this] { select(std::min(keyframeCount() - 1, selected_ + 1)); });
  connect(find_, &QPushButton::clicked, this,
          [this] { runQuery(static_cast<QuerySource>(source_->currentIndex()), top_n_->value()); });
  connect(results_, &QTableWidget::cellClicked, this, [this](int row, int) {
    if (row >= 0 && row < static_cast<int>(hits_.size())) select(hits_[static_cast<std::size_t>(row)].index);
  });
  setLibrary(nullptr);
}

KeyframeBrowser::~KeyframeBrowser() = default;

int KeyframeBrowser::keyframeCount() const { return map_ ? static_cast<int>(map_->keyframes.size()) : 0; }

void KeyframeBrowser::setLibrary(std::shared_ptr<const HybridMap> map) {
  map_ = std::move(map);
  hits_.clear();
  results_->setRowCount(0);
  query_status_->clear();
  index_.reset();
  const int n = keyframeCount();
  for (QWidget* w : std::initializer_list<QWidget*>{number_, prev_, next_, source_, top_n_, find_}) {
    w->setEnabled(n > 0);
  }
  selected_ = -1;
  if (n == 0) {
    summary_->setText(map_ ? tr("This map has no keyframes.")
                           : tr("No keyframe library: open a project whose map is an .lsmap built with keyframes "
                                "(locstudio-batch build-map LOG --out MAP.lsmap)."));
    details_->clear();
    image_->setPixmap({});
    image_->setText(tr("no keyframe"));
    gist_->setGist({});
    return;
  }
  index_ = std::make_unique<GistIndex>(kGistSize);
  index_->Reserve(static_cast<std::size_t>(n));
  std::size_t points = 0;
  for (int i = 0; i < n; ++i) {
    const Keyframe& kf = map_->keyframes[static_cast<std::size_t>(i)];
    points += kf.PointCount();
    (void)index_->Add(kf.gist, i);  // Validate() held the size; a bad value only leaves it out of retrieval
  }
  summary_->setText(tr("%1 keyframes, %2 3-D points; GIST %3 values each").arg(n).arg(points).arg(kGistSize));
  QSignalBlocker block(number_);
  number_->setRange(1, n);
  select(0);
}

void KeyframeBrowser::setLog(std::shared_ptr<const SensorLog> log, Trajectory ground_truth) {
  log_ = std::move(log);
  ground_truth_ = std::move(ground_truth);
  start_ = log_ && !log_->empty() ? log_->StartStamp() : 0;
  source_->setItemData(1, log_ && log_->has_camera ? QVariant() : QVariant(0), Qt::UserRole - 1);  // disable
}

void KeyframeBrowser::select(int index) {
  if (index < 0 || index >= keyframeCount()) return;
  const bool changed = index != selected_;
  selected_ = index;
  {
    QSignalBlocker block(number_);
    number_->setValue(index + 1);
  }
  showSelected();
  if (changed) emit keyframeSelected(index);
}

void KeyframeBrowser::showSelected() {
  const Keyframe& kf = map_->keyframes[static_cast<std::size_t>(selected_)];
  details_->setText(tr("id %1 · t %2 s · %3\n%4 ORB keypoints, %5 with a 3-D point")
                        .arg(kf.id)
                        .arg(StampToSeconds(kf.stamp - start_), 0, 'f', 2)
                        .arg(PoseText(kf.T_map_base))
                        .arg(kf.keypoints.size())
                        .arg(kf.PointCount()));
  keypoints_drawn_ = 0;
  auto rgb = DecodeRgb(kf);
  QImage image = rgb.ok() ? ToQImage(*rgb) : QImage();
  if (image.isNull()) {
    image_->setPixmap({});
    image_->setText(rgb.ok() ? tr("unsupported image format") : QString::fromStdString(rgb.status().message()));
  } else {
    keypoints_drawn_ = DrawKeypoints(kf, &image);
    image_->setPixmap(QPixmap::fromImage(
        image.scaled(image_->size().expandedTo({200, 150}), Qt::KeepAspectRatio, Qt::SmoothTransformation)));
  }
  gist_->setGist(kf.gist);
}

std::optional<std::vector<float>> KeyframeBrowser::cameraGistAtCursor(Timestamp* stamp) {
  if (!log_ || !log_->has_camera) return std::nullopt;
  std::size_t i = log_->Seek(cursor_ + 1);  // the last RGB-D frame at or before the cursor
  const RgbdFrame* frame = nullptr;
  while (i > 0 && frame == nullptr) frame = std::get_if<RgbdFrame>(&(*log_)[--i]);
  if (frame == nullptr) return std::nullopt;
  auto rgb = frame->Rgb();
  if (!rgb.ok()) return std::nullopt;
  if (!extractor_) {
    auto made = GistExtractor::Create(GistConfig{});
    if (!made.ok()) return std::nullopt;
    extractor_ = std::make_unique<GistExtractor>(std::move(*made));
  }
  auto gist = extractor_->Compute(**rgb);
  if (!gist.ok()) return std::nullopt;
  *stamp = frame->stamp;
  return std::vector<float>(gist->values.begin(), gist->values.end());
}

bool KeyframeBrowser::runQuery(QuerySource source, int top_n) {
  hits_.clear();
  if (!index_ || index_->size() == 0) {
    showHits(tr("no keyframes to retrieve from"));
    return false;
  }
  std::vector<float> query;
  std::optional<Eigen::Vector2d> truth;
  QString what;
  if (source == QuerySource::kSelectedKeyframe) {
    const Keyframe& kf = map_->keyframes[static_cast<std::size_t>(selected_)];
    query = kf.gist;
    truth = kf.T_map_base.ToPose2().translation();
    what = tr("keyframe %1").arg(selected_ + 1);
  } else {
    Timestamp stamp = 0;
    auto gist = cameraGistAtCursor(&stamp);
    if (!gist) {
      showHits(tr("no camera frame at the cursor"));
      return false;
    }
    query = std::move(*gist);
    if (auto gt = ground_truth_.At(stamp)) truth = gt->ToPose2().translation();
    what = tr("camera frame at %1 s").arg(StampToSeconds(stamp - start_), 0, 'f', 2);
  }
  auto matches = index_->TopN(query, top_n);
  if (!matches.ok()) {
    showHits(QString::fromStdString(matches.status().message()));
    return false;
  }
  for (const GistMatch& m : *matches) {
    KeyframeQueryHit hit{static_cast<int>(m.id), m.distance, std::nullopt};
    if (truth) {
      hit.offset_m =
          (map_->keyframes[static_cast<std::size_t>(m.id)].T_map_base.ToPose2().translation() - *truth).norm();
    }
    hits_.push_back(hit);
  }
  showHits(tr("query: %1").arg(what));
  return true;
}

void KeyframeBrowser::showHits(const QString& what) {
  query_status_->setText(what);
  results_->setRowCount(static_cast<int>(hits_.size()));
  std::vector<int> indices;
  for (std::size_t r = 0; r < hits_.size(); ++r) {
    const KeyframeQueryHit& h = hits_[r];
    const int row = static_cast<int>(r);
    results_->setItem(row, 0, new QTableWidgetItem(QString::number(row + 1)));
    results_->setItem(row, 1, new QTableWidgetItem(QString::number(h.index + 1)));
    results_->setItem(row, 2, new QTableWidgetItem(QString::number(h.distance, 'f', 3)));
    results_->setItem(row, 3, new QTableWidgetItem(h.offset_m ? QString::number(*h.offset_m, 'f', 2) : tr("—")));
    indices.push_back(h.index);
  }
  emit queryChanged(indices);
}

QString KeyframeBrowser::statusText() const { return query_status_->text(); }

}  // namespace locstudio

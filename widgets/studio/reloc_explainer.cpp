#include "widgets/studio/reloc_explainer.h"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QPixmap>
#include <QTableWidget>
#include <QVBoxLayout>

#include "engine/report/reloc_explain.h"
#include "maps/hybrid_map.h"
#include "widgets/studio/reloc_map_crop.h"

namespace locstudio {

namespace {

QPixmap PixmapOf(const Image& im, int w, int h) {
  if (im.empty() || im.type != PixelType::kU8 || (im.channels != 1 && im.channels != 3)) return {};
  const QImage view(im.data.data(), im.width, im.height, im.width * im.channels,
                    im.channels == 3 ? QImage::Format_RGB888 : QImage::Format_Grayscale8);
  return QPixmap::fromImage(view.scaled(w, h, Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

QString Num(double v, int decimals) { return QString::number(v, 'f', decimals); }

const QSize kMapCropSize(420, 300);

}  // namespace

RelocExplainer::RelocExplainer(QWidget* parent)
    : QDialog(parent),
      title_(new QLabel(this)),
      query_(new QLabel(this)),
      map_crop_(new QLabel(this)),
      thumbs_(new QHBoxLayout()),
      candidates_(new QTableWidget(this)),
      judgement_(new QLabel(this)),
      verdict_(new QLabel(this)) {
  setWindowTitle(tr("Relocalization attempt"));
  setModal(false);
  auto* layout = new QVBoxLayout(this);
  QFont bold = title_->font();
  bold.setBold(true);
  title_->setFont(bold);
  layout->addWidget(title_);
  auto* images = new QHBoxLayout();
  query_->setFixedSize(320, 240);
  query_->setAlignment(Qt::AlignCenter);
  query_->setStyleSheet("background:#202020;color:#c0c0c0");
  auto* query_box = new QVBoxLayout();
  query_box->addWidget(query_);
  query_box->addWidget(new QLabel(tr("query: the camera at the attempt"), this));
  images->addLayout(query_box);
  images->addLayout(thumbs_, 1);
  layout->addLayout(images);
  candidates_->setColumnCount(6);
  candidates_->setHorizontalHeaderLabels(
      {tr("rank"), tr("keyframe"), tr("PnP inliers / matches"), tr("pose from"), tr("Scan2Map"), tr("pose x, y, θ")});
  candidates_->horizontalHeader()->setStretchLastSection(true);
  candidates_->verticalHeader()->hide();
  candidates_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(new QLabel(tr("Candidates ranked by their Scan2Map score (Eq. 4), best first; on the map: "
                                  "cluster centres (green, by rank) with a line to their LiDAR-refined pose, the best "
                                  "candidate (blue), the current pose (orange), the ground truth (black):"),
                               this));
  auto* ranks = new QHBoxLayout();
  ranks->addWidget(candidates_, 1);
  map_crop_->setFixedSize(kMapCropSize);
  map_crop_->setAlignment(Qt::AlignCenter);
  map_crop_->setStyleSheet("background:#e0e4e8;color:#707070");
  ranks->addWidget(map_crop_);
  layout->addLayout(ranks, 1);
  judgement_->setWordWrap(true);
  verdict_->setWordWrap(true);
  verdict_->setFont(bold);
  layout->addWidget(judgement_);
  layout->addWidget(verdict_);
  resize(1180, 760);
}

void RelocExplainer::setAttempt(const RelocAttempt& attempt, int index, const QString& run_name, Timestamp log_start,
                                const HybridMap* map, const std::optional<Image>& query, const OccupancyGrid* grid,
                                const std::optional<Pose2>& truth) {
  attempt_ = attempt;
  index_ = index;
  title_->setText(tr("%1, attempt %2 at %3 s · trigger: %4 · %5 clusters, %6 candidates")
                      .arg(run_name)
                      .arg(index)
                      .arg(QString::fromStdString(FormatSeconds(attempt.stamp - log_start, 2)))
                      .arg(QString::fromStdString(attempt.trigger))
                      .arg(attempt.observation.clusters.size())
                      .arg(attempt.candidates.size()));
  const QPixmap q = query ? PixmapOf(*query, 320, 240) : QPixmap();
  query_->setPixmap(q);
  if (q.isNull()) query_->setText(tr("no camera frame at this stamp"));
  fillThumbnails(map);
  fillCandidates();
  const QImage crop = grid != nullptr ? RelocMapCrop(*grid, attempt, truth, kMapCropSize) : QImage();
  map_crop_->setPixmap(crop.isNull() ? QPixmap() : QPixmap::fromImage(crop));
  if (crop.isNull()) map_crop_->setText(tr("no map grid"));
  judgement_->setText(judgementText());
  verdict_->setText(verdictText());
  verdict_->setStyleSheet(attempt.accepted ? "color:#1a7f37" : "color:#707070");
}

void RelocExplainer::fillThumbnails(const HybridMap* map) {
  while (QLayoutItem* item = thumbs_->takeAt(0)) {
    delete item->widget();
    delete item;
  }
  thumbnails_with_image_ = 0;
  const auto& top = attempt_.observation.top;
  for (std::size_t i = 0; i < top.size() && i < static_cast<std::size_t>(kTopK); ++i) {
    QPixmap pix;
    if (map != nullptr && top[i].keyframe < map->keyframes.size()) {
      if (auto rgb = DecodeRgb(map->keyframes[top[i].keyframe]); rgb.ok()) pix = PixmapOf(*rgb, 150, 112);
    }
    thumbnails_with_image_ += pix.isNull() ? 0 : 1;
    auto* box = new QWidget(this);
    auto* v = new QVBoxLayout(box);
    v->setContentsMargins(0, 0, 0, 0);
    auto* image = new QLabel(box);
    image->setFixedSize(150, 112);
    image->setAlignment(Qt::AlignCenter);
    image->setStyleSheet("background:#e0e4e8");
    if (!pix.isNull()) image->setPixmap(pix);
    v->addWidget(image);
    v->addWidget(new QLabel(tr("#%1 keyframe %2\nd_rs %3  d_nrs %4")
                                .arg(i + 1)
                                .arg(top[i].id)
                                .arg(Num(top[i].distance, 3))
                                .arg(Num(top[i].d_nrs, 2)),
                            box));
    v->addStretch(1);
    thumbs_->addWidget(box);
  }
  thumbs_->addStretch(1);
}

void RelocExplainer::fillCandidates() {
  const auto& cands = attempt_.candidates;
  candidates_->setRowCount(static_cast<int>(cands.size()));
  for (std::size_t r = 0; r < cands.size(); ++r) {
    const RelocCandidate& c = cands[r];
    const QStringList cells = {QString::number(r + 1),
                               QString::number(c.keyframe.id),
                               QStringLiteral("%1 / %2").arg(c.pnp_inliers).arg(c.pnp_matches),
                               c.pnp_refined ? tr("PnP, LiDAR-refined") : tr("keyframe, LiDAR-refined"),
                               QStringLiteral("%1 (mean %2)").arg(Num(c.scan.score, 1), Num(c.scan.mean(), 2)),
                               QStringLiteral("%1, %2 m, %3°")
                                   .arg(Num(c.pose.x(), 2), Num(c.pose.y(), 2), Num(c.pose.yaw() * 57.29577951, 1))};
    for (int k = 0; k < cells.size(); ++k) candidates_->setItem(static_cast<int>(r), k, new QTableWidgetItem(cells[k]));
  }
  candidates_->resizeColumnsToContents();
}

QString RelocExplainer::judgementText() const {
  const RelocAttempt& a = attempt_;
  QString current = a.current_scan ? tr("current pose's Scan2Map %1 (mean %2)")
                                         .arg(Num(a.current_scan->score, 1), Num(a.current_scan->mean(), 2))
                                   : tr("no current pose (the tracker was lost)");
  QString eq5;
  if (a.judgement.judged) {
    eq5 = tr("Eq. 5: d_pose %1 m against T_pose %2 m").arg(Num(a.judgement.d_pose_m, 2), Num(a.judgement.t_pose_m, 2));
  } else if (a.judgement.below_least) {
    eq5 = tr("Eq. 5: refused before the distance test, d_nrs at or below l_nrs (T_pose 0)");
  } else {
    eq5 = tr("Eq. 5: not judged (no current pose), T_pose %1 m").arg(Num(a.judgement.t_pose_m, 2));
  }
  return current + " · " + eq5;
}

QString RelocExplainer::verdictText() const { return QString::fromStdString(RelocVerdict(attempt_)); }

bool RelocExplainer::showsQueryImage() const { return !query_->pixmap().isNull(); }

bool RelocExplainer::showsMapCrop() const { return !map_crop_->pixmap().isNull(); }

int RelocExplainer::thumbnailCount() const { return thumbnails_with_image_; }

}  // namespace locstudio

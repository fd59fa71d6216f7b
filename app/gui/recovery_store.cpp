#include "app/gui/recovery_store.h"

#include <QDir>
#include <QSettings>
#include <QStandardPaths>

#include "engine/core/published_output.h"
#include "engine/io/gt_points_io.h"
#include "engine/io/map_server.h"

namespace locstudio {

RecoveryStore::RecoveryStore(QString dir) : dir_(std::move(dir)) {
  if (dir_.isEmpty()) dir_ = QStandardPaths::writableLocation(QStandardPaths::AppDataLocation) + "/recovery";
}

bool RecoveryStore::exists() const { return QFile::exists(dir_ + "/info.ini"); }

Status RecoveryStore::save(const QString& project_path, const OccupancyGrid& map, const OccupancyGrid& mask,
                           const std::vector<GroundTruthPoint>& points) const {
  // Staged and published as one folder: a reader sees the previous
  // recovery set or this one, never this map beside the previous mask.
  LS_ASSIGN_OR_RETURN(const auto output, PublishedOutput::Begin(dir_.toStdString(), PublishedOutput::Start::kEmpty));
  const std::string d = output->staging() + "/";
  // A raw-mode map keeps every cell value (map_server "raw": value = grey).
  MapServerMetadata raw;
  raw.resolution_m = map.resolution();
  raw.origin = map.origin();
  raw.mode = "raw";
  LS_RETURN_IF_ERROR(WriteMapServerMap(d + "map.yaml", map, raw));
  LS_RETURN_IF_ERROR(WriteMapServerMap(d + "mask.yaml", mask, raw));
  LS_RETURN_IF_ERROR(WriteGtPointsCsv(d + "gt_points.csv", points));
  // QSettings writes info.ini (through a temporary file and a rename) and
  // quotes and escapes what INI syntax needs, the way load() reads it back:
  // a path with a comma, a semicolon or an '=' in it stays one value.
  {
    QSettings info(QString::fromStdString(d) + "info.ini", QSettings::IniFormat);
    info.clear();
    info.setValue("recovery/project", project_path);
    info.setValue("recovery/saved_at", QDateTime::currentDateTime().toString(Qt::ISODate));
    info.sync();
    if (info.status() != QSettings::NoError) return IoError(dir_.toStdString() + "/info.ini: cannot write");
  }
  return output->Publish();
}

Expected<RecoveredEdits> RecoveryStore::load() const {
  RecoveredEdits out;
  QSettings info(dir_ + "/info.ini", QSettings::IniFormat);
  out.project_path = info.value("recovery/project").toString();
  out.saved_at = QDateTime::fromString(info.value("recovery/saved_at").toString(), Qt::ISODate);
  const std::string d = dir_.toStdString() + "/";
  LS_ASSIGN_OR_RETURN(out.map, ReadMapServerMap(d + "map.yaml"));
  if (auto mask = ReadMapServerMap(d + "mask.yaml"); mask.ok()) {
    out.mask = std::move(*mask);
    out.has_mask = true;
  }
  if (auto pts = ReadGtPointsCsv(d + "gt_points.csv"); pts.ok()) out.gt_points = std::move(*pts);
  return out;
}

void RecoveryStore::clear() const { QDir(dir_).removeRecursively(); }

}  // namespace locstudio

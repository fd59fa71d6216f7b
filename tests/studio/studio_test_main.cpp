// GoogleTest main for the studio tests: a QApplication (offscreen or Xvfb,
// as the ctest entry sets it up), a 3.3 core default surface format, and
// Qt's test mode for QSettings / QStandardPaths so no user file is touched.

#include <gtest/gtest.h>

#include <QApplication>
#include <QStandardPaths>
#include <QSurfaceFormat>

int main(int argc, char** argv) {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  QSurfaceFormat::setDefaultFormat(format);
  QStandardPaths::setTestModeEnabled(true);
  QApplication app(argc, argv);
  QCoreApplication::setOrganizationName("locstudio-tests");
  QCoreApplication::setApplicationName("locstudio-tests");
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}

#pragma once
// Opening a project in the studio's main window from a test, as a user's
// File > Open does: the window loads it (and starts the project's runs) off
// the GUI thread and signals projectOpened when done. These helpers spin
// the event loop until then (WaitUntil), so the tests say what they check,
// not how they wait.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include <QObject>
#include <QString>
#include <QTest>

#include "app/gui/studio_window.h"
#include "tests/studio/event_loop_watch.h"
#include "widgets/studio/run_manager.h"
#include "widgets/studio/runs_model.h"

namespace locstudio::testing {

inline constexpr int kOpenTimeoutMs = 180000;

// How an open ended: `finished` when projectOpened came within the
// timeout, `ok` its success flag (the window's lastError() says why not).
struct OpenOutcome {
  bool finished = false;
  bool ok = false;
  explicit operator bool() const { return finished && ok; }
};

// Runs `open` (anything that makes `window` open a project: openProject,
// offerRecovery, a menu action) and waits for its projectOpened.
inline OpenOutcome OpenAndWait(StudioWindow* window, const std::function<void()>& open,
                               int timeout_ms = kOpenTimeoutMs) {
  OpenOutcome outcome;
  auto c = QObject::connect(window, &StudioWindow::projectOpened, [&](bool success, const QString&) {
    outcome.finished = true;
    outcome.ok = success;
  });
  open();
  WaitUntil([&] { return outcome.finished; }, timeout_ms);
  QObject::disconnect(c);
  return outcome;
}

// window->openProject(path) and the wait for its projectOpened.
inline OpenOutcome OpenProject(StudioWindow* window, const std::string& path, int timeout_ms = kOpenTimeoutMs) {
  return OpenAndWait(
      window, [&] { window->openProject(QString::fromStdString(path)); }, timeout_ms);
}

// Waits until the runs model holds at least `min_runs` runs and the run
// manager is idle (the project's initial runs are done).
inline bool WaitForRuns(StudioWindow* window, int min_runs = 0, int timeout_ms = kOpenTimeoutMs) {
  return WaitUntil([&] { return window->runsModel()->rowCount() >= min_runs && !window->runManager()->isBusy(); },
                   timeout_ms);
}

// Shows `window` at the size the tests' screenshots have (1280 x 800),
// opens the project at `path` and waits for at least `min_runs` runs and
// an idle run manager; the failure says which step did not happen.
inline ::testing::AssertionResult ShowAndOpen(StudioWindow* window, const std::string& path, int min_runs) {
  window->resize(1280, 800);
  window->show();
  if (!QTest::qWaitForWindowExposed(window)) return ::testing::AssertionFailure() << "the window was never exposed";
  const OpenOutcome opened = OpenProject(window, path);
  if (!opened.finished) return ::testing::AssertionFailure() << "opening " << path << " did not finish";
  if (!opened.ok) return ::testing::AssertionFailure() << window->lastError().toStdString();
  if (!WaitForRuns(window, min_runs)) return ::testing::AssertionFailure() << "the runs did not finish";
  return ::testing::AssertionSuccess();
}

}  // namespace locstudio::testing

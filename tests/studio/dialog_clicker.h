#pragma once
// DialogClicker: clicks a button of a message box once it is shown, for
// tests driving actions that open one (Save's project-change dialog, the
// unsaved-edits question on quit).

#include <QAbstractButton>
#include <QApplication>
#include <QMessageBox>
#include <QTimer>

namespace locstudio::testing {

// Clicks the button named `button` of the first message box whose buttons
// include one so named, once it is shown (polled, since Save's dialog runs
// its own event loop); `grab_to` saves a picture of the box first.
class DialogClicker {
 public:
  DialogClicker(const QString& button, const QString& grab_to = {}) : button_(button), grab_to_(grab_to) {
    timer_.setInterval(50);
    QObject::connect(&timer_, &QTimer::timeout, [this] {
      for (QWidget* w : QApplication::topLevelWidgets()) {
        auto* box = qobject_cast<QMessageBox*>(w);
        if (box == nullptr || !box->isVisible()) continue;
        for (QAbstractButton* b : box->buttons()) {
          if (b->objectName() != button_ && b->text().remove('&') != button_) continue;
          text_ = box->text() + "\n" + box->informativeText();
          if (!grab_to_.isEmpty()) box->grab().save(grab_to_);
          timer_.stop();
          b->click();
          return;
        }
      }
    });
    timer_.start();
  }
  bool clicked() const { return !text_.isEmpty(); }
  QString text() const { return text_; }

 private:
  QString button_, grab_to_, text_;
  QTimer timer_;
};

}  // namespace locstudio::testing

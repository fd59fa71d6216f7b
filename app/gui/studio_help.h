#pragma once
// The Help menu's texts, as functions the tests can call: the shortcuts of
// a menu bar's actions, the README's studio section, the About text.

#include <vector>

#include <QString>

class QMenuBar;

namespace locstudio {

struct ShortcutRow {
  QString menu;    // "File", "File > Open recent"
  QString action;  // without the '&' mnemonics
  QString keys;    // every shortcut, native text, ", "-separated
};

// Every action under `bar`'s menus that has a shortcut, in menu order.
std::vector<ShortcutRow> MenuShortcuts(const QMenuBar* bar);
// README.md's "## The studio" section (heading included, up to the next
// "## " heading); empty when there is none.
QString StudioGuideMarkdown(const QString& readme);
// locstudio's version (the batch tool's, engine/report's ProgramVersion),
// build type, compiler, build date and git id, and the Qt version (HTML).
QString AboutText();

}  // namespace locstudio

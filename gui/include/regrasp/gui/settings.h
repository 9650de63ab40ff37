#pragma once
// The studio's remembered settings: defaults shipped in the resources, the user's own in QSettings.
#include <QByteArray>
#include <QSettings>
#include <QStringList>
#include <QVariant>
#include <memory>

namespace regrasp::gui {

/// Reads a key from the user's settings, else from the shipped defaults
/// (resources/studio-defaults.ini). A non-persistent instance (headless runs, tests) only reads
/// the defaults and never writes, so a script renders the same image on any machine.
class StudioSettings {
public:
  explicit StudioSettings(bool persistent);
  bool persistent() const { return user_ != nullptr; }

  QVariant value(const QString& key) const;
  void setValue(const QString& key, const QVariant& value);

  /// Most recent first, existing files only, at most kMaxRecent.
  QStringList recentFiles() const;
  void addRecentFile(const QString& path);
  void clearRecentFiles();
  static constexpr int kMaxRecent = 8;

  QByteArray windowGeometry() const;
  QByteArray windowState() const;
  void saveWindow(const QByteArray& geometry, const QByteArray& state);

private:
  std::unique_ptr<QSettings> user_;
  std::unique_ptr<QSettings> defaults_;
  QStringList sessionRecent_;  // non-persistent mode keeps recent files for the session only
};

}  // namespace regrasp::gui

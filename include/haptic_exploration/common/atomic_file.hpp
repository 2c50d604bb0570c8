#pragma once
// Files replaced so that a crash, a kill -9 or a full disk at any instant leaves either the
// complete old file or the complete new one, never a torn or empty file.

#include <string>
#include <string_view>

namespace haptic_exploration {

/// The temporary file writeFileAtomically(path, ...) writes before renaming: `path` + ".partial",
/// in the same folder (a rename never crosses file systems). One per target, so a save that was
/// killed leaves at most this file behind and the next save of the same path reclaims it.
std::string partialFilePath(const std::string& path);

/// Replaces `path` with `bytes`: writes the temporary file (every write checked), fsyncs and
/// closes it (checked), renames it over `path`, then fsyncs the folder so the rename itself is
/// durable. Concurrent saves of the same path are serialised by a lock on the temporary file.
/// On any failure the temporary file is removed, `path` is left exactly as it was, and
/// std::runtime_error names the file and the system's reason (e.g. "No space left on device").
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// Renames `from` over `to` (one atomic rename(2), so a reader sees the old `to` or the new
/// one), then fsyncs the folder so the rename is durable. Both must be in the same folder.
/// @throw std::runtime_error naming both files and the system's reason.
void renameDurably(const std::string& from, const std::string& to);

/// Removes `path`'s temporary file (partialFilePath) if one is left over from a killed save and
/// no save is writing it now (its lock is free); returns whether one was removed. Needed where a
/// temporary file's target is not saved again (the next writeFileAtomically(path) reuses it).
/// @throw std::runtime_error naming the file if it exists and cannot be removed.
bool reclaimPartialFile(const std::string& path);

}  // namespace haptic_exploration

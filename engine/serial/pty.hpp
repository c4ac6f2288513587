#pragma once
// A pseudo-terminal for the controller twin (docs/send.md): the twin holds the master side;
// a sender opens the slave's path as it would open a serial adapter.

#include <string>

namespace olp::serial {

class PseudoTerminal {
 public:
  /// A new pseudo-terminal: its slave's path readable and writable by its owner only (mode
  /// 0600), set to raw bytes so that nothing is echoed before a sender sets it. The twin keeps
  /// the slave open itself, so that a sender may close and open it again. Throws
  /// std::runtime_error where the system has no pseudo-terminals to give.
  PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;
  ~PseudoTerminal();

  const std::string& path() const { return path_; }  ///< the slave's path, /dev/pts/N
  int master() const { return master_; }              ///< the twin's side, non-blocking

 private:
  int master_ = -1;
  int slave_ = -1;
  std::string path_;
};

}  // namespace olp::serial

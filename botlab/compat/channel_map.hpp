#pragma once
// Which channel of the current MBot stack corresponds to which of BotLab's, and how: the one
// table the translating node (mbot_compat) builds its subscriptions from and prints.
#include <string>
#include <vector>

namespace botlab::compat {

enum class Correspondence {
  kTranslated,  // different types (told apart by fingerprint where the channel is the same):
                // translation.hpp converts them
  kRenamed,     // the same bytes on a different channel name: copied across
  kShared,      // the same channel and the same bytes: both stacks already hear each other,
                // republishing would only duplicate
};

struct ChannelPair {
  std::string mbot_channel, mbot_type;      // current MBot (mbot_lcm_msgs)
  std::string botlab_channel, botlab_type;  // BotLab (lcmtypes)
  Correspondence correspondence;
  std::string note;  // what the user should know ("" when nothing)
};

const std::vector<ChannelPair>& channel_pairs();

const char* to_string(Correspondence c);

}  // namespace botlab::compat

#pragma once
// One config file serves every subcommand: each reads its own keys, and before rejectUnknown() this marks
// every other block's keys as known, so that config/default.toml (or a file written for another subcommand)
// is accepted everywhere while a typo still fails.
#include "stylewalk/io/Config.hpp"

void acceptEveryKey(stylewalk::io::Config& c);

// Writing files all or nothing (private header): the rule every output follows is
// core/detail/output_file.hpp (unique temporaries, fsync and rename, never a foreign file, an
// input or a non-regular file, one writer at a time).
#pragma once

#include "core/detail/output_file.hpp"

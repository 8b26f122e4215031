# cmake -DIN=<header> -DOUT=<file> -P install_header.cmake
# The installed copy of a public header: its includes of maglev's own headers ("io/csv.h") become
# <maglev/io/csv.h>, the form a consumer writes, so that the installed tree needs only
# <prefix>/include on the include path and no maglev folder name can clash with a consumer's.
file(READ ${IN} text)
string(REGEX REPLACE
  "#include \"((common|io|rig|ring|sim|tuned_lc|ball_levitator|inductance|special|signal|results|identify|design|reports)/[^\"]+)\""
  "#include <maglev/\\1>" text "${text}")
file(WRITE ${OUT}.tmp "${text}")
file(RENAME ${OUT}.tmp ${OUT})

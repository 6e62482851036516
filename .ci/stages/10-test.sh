# budget: 480
# The README's test command, word for word.
set -euo pipefail
tools/test

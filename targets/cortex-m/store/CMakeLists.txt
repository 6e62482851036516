# rprime::store: NOR-flash persistence of the learned table (two CRC'd
# slots) and a RAM-backed NOR fake with a power-cut hook. Portable and
# freestanding: built for the host tests and for the Cortex-M firmware.
rprime_add_library(rprime_store ALIAS store FREESTANDING SOURCES src/nor_flash_fake.cpp PUBLIC rprime::core)

# Tests of the targets' portable parts (label `targets`): the NOR-flash
# policy store. Built for the host and every cross target.
rprime_add_test(store_test LABELS targets
  SOURCES store_test.cpp
  LIBS rprime::store rprime::core rprime::panic_host)

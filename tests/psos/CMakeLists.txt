rprime_add_test(psos_codec_test LABELS psos
  SOURCES codec_test.cpp parser_test.cpp
  LIBS rprime::psos rprime_test_fakes)
rprime_add_test(psos_client_test LABELS psos
  SOURCES client_test.cpp
  LIBS rprime::psos rprime_test_fakes)

# firmware-adapters tests: MAC decoder, every adapter (real examples, every split, garbage),
# encoders (round trips), and the replay of the fuzz seed corpora.
trk_add_cmocka_test(test_adapters_mac SOURCES test_mac.c LIBS trka_static)
trk_add_cmocka_test(test_adapters_parsers SOURCES test_adapters.c common.c LIBS trka_static)

# DDS Security: the test CA, the documents, a graph's grants, and a secured participant.
ambidex_test(NAME security_test SOURCES security_test.cpp DEPS ambidex_framework)

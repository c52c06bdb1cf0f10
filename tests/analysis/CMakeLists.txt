# Tests of the analysis module: each engineer appends its forcechain_test(NAME ...) entries.

"""What several test modules share (no tests here): a test module imports these, never another
test module. tests/ is on sys.path when pytest runs (its rootdir-relative import of test modules)."""

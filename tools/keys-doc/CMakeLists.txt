# gardner-keys-doc: prints docs/keys.md from the key table (keys.h), so that
# the page cannot drift from what the readers accept; test_keys_doc checks
# the page against it.  A development tool: built, not installed.
add_executable(gardner-keys-doc keys_doc.cpp)
target_link_libraries(gardner-keys-doc PRIVATE gardner)

# gardner-keys-doc: prints docs/keys.md from the key tables every reader
# registers (keys.h), so that the page cannot drift from what the readers
# accept; test_keys_doc checks the page against it.  It links every reader
# (the plug-in's name parser, the scene library, gardner-aa's setups), so it
# lives with the tests: built, not installed.
add_executable(gardner-keys-doc keys_doc.cpp)
target_link_libraries(gardner-keys-doc PRIVATE gardner_name gardner_scene
                      gardner_aa_lib)

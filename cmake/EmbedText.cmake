# Built-in text files (the material sets under data/materials/) compiled into a target as
# `const char* const NAME` in namespace NS, so that a binary needs no data folder at run time.
# The file is a configure dependency: editing it re-runs CMake and rebuilds the text.
function(sekiryu_embed_text target ns name file)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} SEKIRYU_EMBED_TEXT)
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR} ${file})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/embedded_${name}.cpp)
  file(CONFIGURE OUTPUT ${out} CONTENT
"// Generated from ${rel} by sekiryu_embed_text (cmake/EmbedText.cmake).
namespace ${ns} {
extern const char* const ${name};
const char* const ${name} = R\"sekiryu(@SEKIRYU_EMBED_TEXT@)sekiryu\";
}
" @ONLY)
  target_sources(${target} PRIVATE ${out})
endfunction()

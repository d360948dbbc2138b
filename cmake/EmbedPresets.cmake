# Writes OUTPUT: a C++ source defining the preset table from every styles/*.json (SOURCE_DIR).
file(GLOB files "${SOURCE_DIR}/styles/*.json")
list(SORT files)
set(body "")
foreach(f ${files})
  get_filename_component(name ${f} NAME_WE)
  file(READ ${f} text)
  string(APPEND body "    {\"${name}\", R\"primshade_json(${text})primshade_json\"},\n")
endforeach()
file(WRITE ${OUTPUT}.new "// Generated from styles/*.json by cmake/EmbedPresets.cmake. Do not edit.
#include \"src/core/preset_table.hpp\"

namespace primshade::detail {

const std::vector<PresetEntry>& presetTable() {
    static const std::vector<PresetEntry> table{
${body}    };
    return table;
}

}  // namespace primshade::detail
")
file(COPY_FILE ${OUTPUT}.new ${OUTPUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUTPUT}.new)

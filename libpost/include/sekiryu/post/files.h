#pragma once
// Products appear whole or not at all: each is written to a temporary name beside it and renamed
// into place once complete, so a reader (ParaView, GIS, a script polling the folder) never sees a
// partial file. Host-only.
#include <string>
#include <vector>

namespace sekiryu::post {

std::string temp_path(const std::string& final_path);            // "<dir>/<stem>.tmp<ext>"
void write_text(const std::string& path, const std::string& text);  // or throws naming the path
void publish(const std::string& tmp, const std::string& path);   // renames tmp to path, or throws
void publish(const std::vector<std::string>& finals);             // renames every temp_path(f) to f
void discard(const std::vector<std::string>& finals);             // removes every temp_path(f)

}  // namespace sekiryu::post

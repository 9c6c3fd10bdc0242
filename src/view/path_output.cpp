#include "view/path_output.h"

#include <cstdio>
#include <iostream>

#include "core/error.h"
#include "io/path_export.h"
#include "view/path_csv.h"

namespace gg::view {

PathOutputs::PathOutputs(std::string output, std::string html) : output_(std::move(output)), html_(std::move(html)) {
  if (!output_.empty()) csv_file_ = path_format(output_, "-o") == PathFormat::csv;
  if (!html_.empty()) {
    std::string ext = std::filesystem::path(html_).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".html" && ext != ".htm") throw UsageError("--html " + html_ + ": expected a .html file");
    require_three();
  }
}

PathOutputs::~PathOutputs() {
  if (stream_) std::fclose(stream_);
}

std::FILE* PathOutputs::open() {
  if (output_.empty() && html_.empty()) return nullptr;
  if (csv_file_) {
    stream_ = std::fopen(output_.c_str(), "w");
    if (!stream_) throw InputError(output_ + ": cannot open for writing");
  } else {
    stream_ = std::tmpfile();
    if (!stream_) throw InputError("cannot create a temporary file for the path");
  }
  std::fprintf(stream_, "t,x,y,z,face,vx,vy,vz,psi,energy\n");
  return stream_;
}

void PathOutputs::finish(const HalfedgeMesh& mesh, const std::string& title, const std::string& path_name) {
  if (!stream_) return;
  std::vector<PathSample> samples;
  if (csv_file_) {
    std::FILE* f = stream_;
    stream_ = nullptr;
    if (std::fclose(f) != 0) throw InputError(output_ + ": write error");
    if (html_.empty()) return;
    samples = read_path_csv(output_, mesh.num_faces());
  } else {
    if (std::fflush(stream_) != 0 || std::ferror(stream_)) throw InputError("write error on the temporary path file");
    std::rewind(stream_);
    std::string text;
    char buf[1 << 16];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, stream_)) > 0;) text.append(buf, n);
    std::fclose(stream_);
    stream_ = nullptr;
    samples = parse_path_csv(text, "the path", mesh.num_faces());
    if (!output_.empty()) write_path(output_, samples);
  }
  if (!html_.empty()) {
    ViewOptions o;
    o.title = title;
    write_view_page(html_, mesh, {{path_name, std::move(samples)}}, o);
  }
}

}  // namespace gg::view

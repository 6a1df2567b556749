// Writes the element sections of the tag reference (models/README.md) from the schema: each
// section from its heading to the end of its attribute table is replaced by
// referenceSection(); the text around and after the tables is kept. The test "models README
// documents every extension element and attribute" fails until this has been run after a
// change of the schema.
//
// usage: model_reference FILE   (FILE: models/README.md)
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "model/schema.h"

namespace {

// Where the section of `element` ends: the end of the first table after its heading.
std::size_t sectionEnd(const std::string& text, std::size_t start) {
  std::size_t at = text.find("\n|", start);
  while (at != std::string::npos && at + 1 < text.size() && text[at + 1] == '|')
    at = text.find('\n', at + 1);
  return at == std::string::npos ? text.size() : at + 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: model_reference FILE   (rewrites the element sections of FILE, "
                 "models/README.md, from the schema)\n";
    return 2;
  }
  const std::string path = argv[1];
  std::ifstream in(path);
  if (!in) {
    std::cerr << "model_reference: cannot read " << path << "\n";
    return 1;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  int written = 0;
  for (const shearer::ElementSpec& e : shearer::modelSchema()) {
    const std::string heading = "### `" + e.name + "`\n";
    const std::size_t start = text.find(heading);
    if (start == std::string::npos) {
      std::cerr << "model_reference: " << path << " has no heading " << heading
                << "add it where the element belongs, then run again\n";
      return 1;
    }
    text.replace(start, sectionEnd(text, start) - start, shearer::referenceSection(e));
    ++written;
  }
  std::ofstream out(path);
  out << text;
  if (!out.flush()) {
    std::cerr << "model_reference: cannot write " << path << "\n";
    return 1;
  }
  std::cout << path << ": " << written << " element sections written from the schema\n";
  return 0;
}

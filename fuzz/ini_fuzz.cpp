// INI reader: parse, then ask for every key as every type, then the unknown-key check.
#include "fuzz_util.hpp"
#include "pm/io/error.hpp"
#include "pm/io/ini.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const pm::io::IniDocument doc = pm::io::IniDocument::parse(pm::fuzz::asString(data, size),
                                                               "fuzz.ini");
    pm::io::ConfigReader reader(doc);
    for (const std::string& name : doc.sectionNames()) {
      for (const std::string& key : doc.section(name)->keys) {
        double d = 0.0;
        int i = 0;
        std::size_t n = 0;
        bool b = false;
        std::string s;
        try { reader.get(name, key, d); } catch (const pm::io::ConfigError&) {}
        try { reader.get(name, key, i); } catch (const pm::io::ConfigError&) {}
        try { reader.get(name, key, n); } catch (const pm::io::ConfigError&) {}
        try { reader.get(name, key, b); } catch (const pm::io::ConfigError&) {}
        try { reader.getInRange(name, key, d, -1.0, 1.0); } catch (const pm::io::ConfigError&) {}
        try { reader.getInRange(name, key, n, std::size_t{1}, std::size_t{100}); }
        catch (const pm::io::ConfigError&) {}
        reader.get(name, key, s);
        if (key.size() > 4 && key.compare(key.size() - 4, 4, "_deg") == 0) {
          try { reader.getDegrees(name, key, d); } catch (const pm::io::ConfigError&) {}
        }
      }
    }
    reader.rejectUnknown();
  } catch (const pm::io::ConfigError&) {
  }
  return 0;
}

#pragma once
// The map viewer page's skeleton, style and script (src/semex/io/viewer/), compiled into the
// io library by cmake/EmbedText.cmake (internal to io/map_viewer).

namespace semex::io::viewer {

extern const char kHtml[];    ///< viewer.html: the skeleton, with {{TITLE}}, {{STYLE}}, {{DATA}}, {{IMAGES}}, {{SCRIPT}}
extern const char kStyle[];   ///< viewer.css
extern const char kScript[];  ///< viewer.js

}  // namespace semex::io::viewer

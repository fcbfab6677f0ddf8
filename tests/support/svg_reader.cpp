#include "svg_reader.h"

#include <cmath>
#include <algorithm>
#include <cstdlib>

#include <tinyxml2.h>

namespace posesketch::testing {

namespace {

std::string attribute(const tinyxml2::XMLElement* e, const char* name) {
    const char* v = e->Attribute(name);
    return v ? v : "";
}

double number(const tinyxml2::XMLElement* e, const char* name) {
    const char* v = e->Attribute(name);
    return v ? std::strtod(v, nullptr) : std::nan("");
}

// "bone left" -> kind "bone", side "left".
void split_class(const std::string& cls, std::string& kind, std::string& side) {
    const auto space = cls.find(' ');
    kind = cls.substr(0, space);
    side = space == std::string::npos ? "" : cls.substr(space + 1);
}

}  // namespace

const SvgLine* SvgPicture::find(const SvgGroup& group, const std::string& from, const std::string& to) {
    for (const SvgLine& line : group.lines)
        if (line.from == from && line.to == to) return &line;
    return nullptr;
}

SvgPicture read_svg(const std::string& text) {
    SvgPicture picture;
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
        picture.error = doc.ErrorStr() ? doc.ErrorStr() : "parse error";
        return picture;
    }
    const tinyxml2::XMLElement* svg = doc.RootElement();
    if (!svg || std::string(svg->Name()) != "svg") {
        picture.error = "the root element is not <svg>";
        return picture;
    }
    picture.parsed = true;
    picture.width = number(svg, "width");
    picture.height = number(svg, "height");
    picture.view_box = attribute(svg, "viewBox");
    for (const auto* e = svg->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const std::string name = e->Name();
        if (name == "title") picture.title = e->GetText() ? e->GetText() : "";
        if (name != "g") continue;
        SvgGroup group;
        group.kind = attribute(e, "class");
        for (const auto* a = e->FirstAttribute(); a; a = a->Next()) group.attributes[a->Name()] = a->Value();
        for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
            const std::string child = c->Name();
            if (child == "line") {
                SvgLine line;
                split_class(attribute(c, "class"), line.kind, line.side);
                line.bone = attribute(c, "data-bone");
                line.from = attribute(c, "data-from");
                line.to = attribute(c, "data-to");
                line.x1 = number(c, "x1"), line.y1 = number(c, "y1");
                line.x2 = number(c, "x2"), line.y2 = number(c, "y2");
                line.stroke = attribute(c, "stroke");
                line.opacity = c->Attribute("stroke-opacity") ? number(c, "stroke-opacity") : 1.0;
                group.lines.push_back(line);
            } else if (child == "circle") {
                group.circles.push_back({attribute(c, "class"), number(c, "cx"), number(c, "cy"), number(c, "r")});
            } else if (child == "text") {
                group.texts.push_back(c->GetText() ? c->GetText() : "");
            }
        }
        picture.groups.push_back(std::move(group));
    }
    return picture;
}

DrawnJoints drawn_joints(const SvgGroup& group) {
    DrawnJoints joints;
    const auto put = [&](const std::string& role, double x, double y) {
        const auto [it, fresh] = joints.at.emplace(role, std::make_pair(x, y));
        if (!fresh && std::hypot(it->second.first - x, it->second.second - y) > 0.01) joints.consistent = false;
    };
    for (const SvgLine& line : group.lines) {
        put(line.from, line.x1, line.y1);
        put(line.to, line.x2, line.y2);
    }
    return joints;
}

PictureFit fit_picture(const std::map<std::string, std::pair<double, double>>& expected, const DrawnJoints& drawn) {
    PictureFit fit;
    double ux = 0, uy = 0, px = 0, py = 0;
    for (const auto& [role, u] : expected) {
        const auto p = drawn.at.find(role);
        if (p == drawn.at.end()) continue;
        ux += u.first, uy += u.second, px += p->second.first, py += p->second.second;
        ++fit.joints;
    }
    if (fit.joints == 0) return fit;
    ux /= fit.joints, uy /= fit.joints, px /= fit.joints, py /= fit.joints;
    double num = 0, den = 0;
    for (const auto& [role, u] : expected) {
        const auto p = drawn.at.find(role);
        if (p == drawn.at.end()) continue;
        num += (u.first - ux) * (p->second.first - px) - (u.second - uy) * (p->second.second - py);
        den += (u.first - ux) * (u.first - ux) + (u.second - uy) * (u.second - uy);
    }
    fit.scale = den > 0 ? num / den : 0;
    fit.x = px - fit.scale * ux;
    fit.y = py + fit.scale * uy;
    for (const auto& [role, u] : expected) {
        const auto p = drawn.at.find(role);
        if (p == drawn.at.end()) continue;
        fit.worst = std::max(fit.worst, std::hypot(fit.x + fit.scale * u.first - p->second.first,
                                                   fit.y - fit.scale * u.second - p->second.second));
    }
    return fit;
}

}  // namespace posesketch::testing

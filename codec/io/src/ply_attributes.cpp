#include "ply_attributes.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <set>

#include "attribute_rules.hpp"

namespace pmc::io::detail {

namespace {

// A group of properties that together make one attribute, when all of the first `required`
// exist as scalars of one type (the others join when they exist with that type too).
struct GroupKind {
    AttributeMeaning meaning;
    const char* name;
    std::array<std::string_view, 4> members;
    std::size_t required;
    bool vertex_only;
};

constexpr std::array<GroupKind, 7> k_groups = {{
    {AttributeMeaning::colour, "colour", {"red", "green", "blue", "alpha"}, 3, false},
    {AttributeMeaning::colour,
     "colour",
     {"diffuse_red", "diffuse_green", "diffuse_blue", "diffuse_alpha"},
     3,
     false},
    {AttributeMeaning::normal, "normal", {"nx", "ny", "nz", ""}, 3, true},
    {AttributeMeaning::texcoord, "texcoord", {"s", "t", "", ""}, 2, true},
    {AttributeMeaning::texcoord, "texcoord", {"u", "v", "", ""}, 2, true},
    {AttributeMeaning::texcoord, "texcoord", {"texture_u", "texture_v", "", ""}, 2, true},
    {AttributeMeaning::texcoord, "texcoord", {"texture_s", "texture_t", "", ""}, 2, true},
}};

// "<first word> <rest>" of a pmc comment's text after its keyword.
std::pair<std::string_view, std::string_view> split_first(std::string_view text) {
    const std::size_t blank = text.find(' ');
    if (blank == std::string_view::npos)
        return {text, {}};
    return {text.substr(0, blank), text.substr(blank + 1)};
}

// The pmc comments, by property.
struct PmcComments {
    std::vector<std::pair<std::string, std::vector<std::string>>> labels;
    struct Corner {
        std::string property;
        AttributeMeaning meaning;
        std::uint32_t components;
    };
    std::vector<Corner> corners;

    const std::vector<std::string>* labels_of(std::string_view property) const {
        for (const auto& [name, texts] : labels) {
            if (name == property)
                return &texts;
        }
        return nullptr;
    }
    const Corner* corner_of(std::string_view property) const {
        for (const Corner& corner : corners) {
            if (corner.property == property)
                return &corner;
        }
        return nullptr;
    }
};

// The pmc comment a line is, if any: its keyword and the text after it.
std::optional<std::pair<std::string_view, std::string_view>> pmc_comment(const MetadataLine& line) {
    if (line.keyword != "comment")
        return std::nullopt;
    const auto [word, rest] = split_first(line.text);
    if (word == k_label_comment || word == k_corner_comment || word == k_metadata_comment)
        return std::make_pair(word, rest);
    return std::nullopt;
}

std::optional<PmcComments::Corner> parse_corner(std::string_view rest) {
    const auto [property, after] = split_first(rest);
    const auto [meaning_text, count_text] = split_first(after);
    const std::optional<AttributeMeaning> meaning = meaning_from_name(meaning_text);
    std::uint32_t components = 0;
    const auto [ptr, ec] =
        std::from_chars(count_text.data(), count_text.data() + count_text.size(), components);
    if (!meaning || property.empty() || ec != std::errc() ||
        ptr != count_text.data() + count_text.size() || components == 0 || components > 16) {
        return std::nullopt;
    }
    return PmcComments::Corner{std::string(property), *meaning, components};
}

PmcComments read_pmc_comments(const PlyHeader& header) {
    PmcComments comments;
    for (const MetadataLine& line : header.comments) {
        const auto pmc = pmc_comment(line);
        if (!pmc)
            continue;
        if (pmc->first == k_label_comment) {
            const auto [property, text] = split_first(pmc->second);
            // A copy, as clang 14 (the fuzzers' compiler) cannot capture a structured binding.
            const auto name = property;
            auto found = std::find_if(comments.labels.begin(), comments.labels.end(),
                                      [&](const auto& entry) { return entry.first == name; });
            if (found == comments.labels.end()) {
                comments.labels.emplace_back(std::string(property), std::vector<std::string>{});
                found = comments.labels.end() - 1;
            }
            found->second.emplace_back(text);
        } else if (pmc->first == k_corner_comment) {
            if (auto corner = parse_corner(pmc->second))
                comments.corners.push_back(std::move(*corner));
        }
    }
    return comments;
}

class ElementPlanner {
  public:
    ElementPlanner(const PlyElement& element, AttributeScope scope,
                   std::vector<PropertyRole>& roles, std::vector<MeshAttribute>& attributes,
                   const PmcComments& comments, std::set<std::string>& consumed)
        : m_element(element),
          m_scope(scope),
          m_roles(roles),
          m_attributes(attributes),
          m_comments(comments),
          m_consumed(consumed) {}

    void plan() {
        for (std::size_t j = 0; j < m_element.properties.size(); ++j) {
            if (m_roles[j].use != PropertyUse::skip)
                continue;
            const PlyProperty& property = m_element.properties[j];
            if (property.is_list) {
                plan_list(j);
            } else if (!plan_group(j)) {
                plan_scalar(j);
            }
        }
    }

  private:
    std::uint32_t add(MeshAttribute attribute) {
        m_attributes.push_back(std::move(attribute));
        return static_cast<std::uint32_t>(m_attributes.size() - 1);
    }

    void plan_list(std::size_t j) {
        const PlyProperty& property = m_element.properties[j];
        if (m_scope != AttributeScope::face)
            return;
        MeshAttribute attribute;
        if (const PmcComments::Corner* corner = m_comments.corner_of(property.name)) {
            attribute.meaning = corner->meaning;
            attribute.components = corner->components;
            m_consumed.insert(property.name);
        } else if (property.name == "texcoord") {
            attribute.meaning = AttributeMeaning::texcoord;
            attribute.components = 2;
        } else {
            return;
        }
        attribute.name = property.name;
        attribute.scope = AttributeScope::corner;
        attribute.type = scalar_type_of(property.type);
        m_roles[j] = PropertyRole{PropertyUse::corner_list, add(std::move(attribute)), 0};
    }

    // The index of an untaken scalar property called `name` of type `type` (or any type when
    // `type` is null), or -1.
    int available(std::string_view name, const PlyType* type) const {
        const int index = name.empty() ? -1 : m_element.find(name);
        if (index < 0)
            return -1;
        const PlyProperty& property = m_element.properties[static_cast<std::size_t>(index)];
        if (property.is_list || m_roles[static_cast<std::size_t>(index)].use != PropertyUse::skip)
            return -1;
        return type == nullptr || property.type == *type ? index : -1;
    }

    bool plan_group(std::size_t j) {
        const PlyProperty& property = m_element.properties[j];
        for (const GroupKind& group : k_groups) {
            if (group.vertex_only && m_scope != AttributeScope::vertex)
                continue;
            if (std::find(group.members.begin(), group.members.end(), property.name) ==
                group.members.end()) {
                continue;
            }
            std::vector<int> members;
            for (std::size_t m = 0; m < group.members.size(); ++m) {
                const int index = available(group.members[m], &property.type);
                if (index < 0 && m < group.required)
                    break;
                if (index >= 0)
                    members.push_back(index);
            }
            if (members.size() < group.required)
                continue;
            MeshAttribute attribute;
            attribute.name = group.name;
            attribute.meaning = group.meaning;
            attribute.scope = m_scope;
            attribute.type = scalar_type_of(property.type);
            attribute.components = static_cast<std::uint32_t>(members.size());
            const std::uint32_t slot = static_cast<std::uint32_t>(m_attributes.size());
            for (std::size_t c = 0; c < members.size(); ++c) {
                const auto index = static_cast<std::size_t>(members[c]);
                attribute.component_names.push_back(m_element.properties[index].name);
                m_roles[index] =
                    PropertyRole{PropertyUse::value, slot, static_cast<std::uint32_t>(c)};
            }
            add(std::move(attribute));
            return true;
        }
        return false;
    }

    void plan_scalar(std::size_t j) {
        const PlyProperty& property = m_element.properties[j];
        MeshAttribute attribute;
        attribute.name = property.name;
        attribute.scope = m_scope;
        attribute.type = scalar_type_of(property.type);
        attribute.components = 1;
        const std::vector<std::string>* labels = m_comments.labels_of(property.name);
        if (m_scope == AttributeScope::face && labels != nullptr &&
            ply_type_is_integer(property.type)) {
            attribute.meaning = AttributeMeaning::label;
            attribute.labels = *labels;
            m_consumed.insert(property.name);
        }
        m_roles[j] = PropertyRole{PropertyUse::value, add(std::move(attribute)), 0};
    }

    const PlyElement& m_element;
    AttributeScope m_scope;
    std::vector<PropertyRole>& m_roles;
    std::vector<MeshAttribute>& m_attributes;
    const PmcComments& m_comments;
    std::set<std::string>& m_consumed;
};

// The metadata lines: every comment and obj_info line but the pmc comments that became part of
// an attribute; pmc-metadata lines as the keyword they name.
std::vector<MetadataLine> metadata_lines(const PlyHeader& header,
                                         const std::set<std::string>& consumed) {
    std::vector<MetadataLine> lines;
    for (const MetadataLine& line : header.comments) {
        const auto pmc = pmc_comment(line);
        if (!pmc) {
            lines.push_back(line);
            continue;
        }
        const auto [word, text] = split_first(pmc->second);
        if (pmc->first == k_metadata_comment && !word.empty()) {
            lines.push_back(MetadataLine{std::string(word), std::string(text)});
        } else if (pmc->first == k_metadata_comment || !consumed.contains(std::string(word))) {
            lines.push_back(line);  // says nothing pmc uses: kept as the comment it is
        }
    }
    return lines;
}

}  // namespace

PlyAttributePlan plan_ply_attributes(const PlyHeader& header, const PlyElement& vertex,
                                     const PlyElement* face, PlyAttributePlan plan,
                                     bool face_values) {
    const PmcComments comments = read_pmc_comments(header);
    std::set<std::string> consumed;
    ElementPlanner(vertex, AttributeScope::vertex, plan.vertex, plan.attributes, comments, consumed)
        .plan();
    if (face != nullptr && face_values) {
        ElementPlanner(*face, AttributeScope::face, plan.face, plan.attributes, comments, consumed)
            .plan();
    }
    plan.metadata = metadata_lines(header, consumed);
    return plan;
}

}  // namespace pmc::io::detail

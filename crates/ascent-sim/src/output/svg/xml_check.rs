//! Test-only minimal XML well-formedness checker for the SVG writer: balanced tags, quoted
//! and unique attributes, known entities only, a single root element (no XML dependency).

/// Minimal XML well-formedness checker used by the tests of this module and of the figure
/// builders: balanced tags, quoted attributes, no raw `<`/`&` in text.
pub(crate) fn check_well_formed(doc: &str) -> Result<usize, String> {
    let bytes = doc.as_bytes();
    let mut stack: Vec<String> = Vec::new();
    let mut i = 0;
    let mut n_elements = 0;
    let mut saw_root = false;
    while i < bytes.len() {
        if bytes[i] == b'<' {
            let rest = &doc[i..];
            if rest.starts_with("<?") {
                let end = rest.find("?>").ok_or("unterminated <?")?;
                i += end + 2;
                continue;
            }
            if rest.starts_with("<!--") {
                let end = rest.find("-->").ok_or("unterminated comment")?;
                i += end + 3;
                continue;
            }
            let end = find_tag_end(rest).ok_or_else(|| format!("unterminated tag at byte {i}"))?;
            let tag = &rest[1..end];
            i += end + 1;
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().ok_or_else(|| format!("stray </{name}>"))?;
                if open != name.trim() {
                    return Err(format!("</{name}> closes <{open}>"));
                }
                continue;
            }
            let self_closing = tag.ends_with('/');
            let body = tag.trim_end_matches('/');
            let name: String = body.chars().take_while(|c| !c.is_whitespace()).collect();
            if name.is_empty()
                || !name.chars().all(|c| c.is_ascii_alphanumeric() || c == ':' || c == '-')
            {
                return Err(format!("bad element name {name:?}"));
            }
            check_attributes(&body[name.len()..])?;
            if stack.is_empty() {
                if saw_root {
                    return Err("more than one root element".into());
                }
                saw_root = true;
            }
            n_elements += 1;
            if !self_closing {
                stack.push(name);
            }
        } else {
            let next = doc[i..].find('<').map_or(bytes.len(), |k| i + k);
            let text = &doc[i..next];
            if !stack.is_empty() || !text.trim().is_empty() {
                check_text(text)?;
                if stack.is_empty() {
                    return Err(format!("text outside the root: {text:?}"));
                }
            }
            i = next;
        }
    }
    if let Some(open) = stack.pop() {
        return Err(format!("<{open}> never closed"));
    }
    if !saw_root {
        return Err("no root element".into());
    }
    Ok(n_elements)
}

/// Index of the `>` ending the tag that starts `rest`, skipping quoted attribute values.
fn find_tag_end(rest: &str) -> Option<usize> {
    let mut quote: Option<char> = None;
    for (k, c) in rest.char_indices().skip(1) {
        match (quote, c) {
            (None, '"' | '\'') => quote = Some(c),
            (Some(q), c) if c == q => quote = None,
            (None, '>') => return Some(k),
            (None, '<') => return None,
            _ => {}
        }
    }
    None
}

/// Checks `name="value"` pairs.
fn check_attributes(attrs: &str) -> Result<(), String> {
    let mut rest = attrs.trim_start();
    let mut seen: Vec<&str> = Vec::new();
    while !rest.is_empty() {
        let eq = rest.find('=').ok_or_else(|| format!("attribute without value: {rest:?}"))?;
        let name = rest[..eq].trim();
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Err(format!("bad attribute name {name:?}"));
        }
        if seen.contains(&name) {
            return Err(format!("duplicate attribute {name}"));
        }
        seen.push(name);
        let after = rest[eq + 1..].trim_start();
        let q = after.chars().next().ok_or("missing attribute value")?;
        if q != '"' && q != '\'' {
            return Err(format!("unquoted attribute {name}"));
        }
        let close = after[1..].find(q).ok_or("unterminated attribute value")?;
        check_text(&after[1..1 + close])?;
        rest = after[close + 2..].trim_start();
    }
    Ok(())
}

/// Checks that `&` only starts a known entity and `<` does not occur.
fn check_text(text: &str) -> Result<(), String> {
    if text.contains('<') {
        return Err(format!("raw < in {text:?}"));
    }
    let mut rest = text;
    while let Some(k) = rest.find('&') {
        let tail = &rest[k..];
        let ok = ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"].iter().any(|e| tail.starts_with(e));
        if !ok {
            return Err(format!("bad entity in {text:?}"));
        }
        rest = &tail[1..];
    }
    Ok(())
}

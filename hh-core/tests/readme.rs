//! The README's example of a domain author's test file is the test file itself, word for word.

#[test]
fn the_readme_shows_the_domain_authors_test_file_as_it_is() {
    let readme = include_str!("../README.md");
    let file = include_str!("domain_author.rs");
    assert!(
        readme.contains(file),
        "hh-core/README.md must show tests/domain_author.rs verbatim"
    );
}

//! The material table: materials by name, with the default at index 0.

use std::collections::HashMap;

use super::fields::Fields;
use super::Result;
use crate::scene::material::Material;

pub const DEFAULT_MATERIAL: &str = "default";

pub struct Materials {
    pub list: Vec<Material>,
    pub names: Vec<String>,
    index: HashMap<String, u32>,
}

impl Default for Materials {
    fn default() -> Self {
        let mut m = Self {
            list: Vec::new(),
            names: Vec::new(),
            index: HashMap::new(),
        };
        m.add(DEFAULT_MATERIAL.into(), Material::default());
        m
    }
}

impl Materials {
    /// Adds a material and returns its index; a second material of the same
    /// name replaces the first (only `default` may be redefined; the scene
    /// decoder refuses other duplicates before calling this).
    pub fn add(&mut self, name: String, material: Material) -> u32 {
        if let Some(&i) = self.index.get(&name) {
            self.list[i as usize] = material;
            return i;
        }
        let i = self.list.len() as u32;
        self.index.insert(name.clone(), i);
        self.names.push(name);
        self.list.push(material);
        i
    }

    /// Adds a material under `name`, or `name#2`, `name#3`... if taken, so
    /// an imported material never replaces another.
    pub fn add_unique(&mut self, name: String, material: Material) -> u32 {
        let mut unique = name.clone();
        let mut n = 1;
        while self.index.contains_key(&unique) {
            n += 1;
            unique = format!("{name}#{n}");
        }
        self.add(unique, material)
    }

    pub fn get(&self, name: &str) -> Option<u32> {
        self.index.get(name).copied()
    }

    /// The index of the material named by `key` in `fields`, if given.
    pub fn resolve(&self, fields: &Fields, key: &'static str) -> Result<Option<u32>> {
        let Some(name) = fields.string(key)? else {
            return Ok(None);
        };
        self.get(name).map(Some).ok_or_else(|| {
            let known: Vec<&str> = self.names.iter().map(String::as_str).collect();
            fields.error(
                key,
                format!("unknown material `{name}`; defined: {}", known.join(", ")),
            )
        })
    }
}

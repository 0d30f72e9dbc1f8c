//! The background tiles' images in the browser: one `<img>` per tile URL, requested once
//! with `crossOrigin = "anonymous"` (so that drawing it leaves the canvas readable, for the
//! tests and for screenshots) and kept while the map pans and zooms; each tells the page
//! when it has loaded or failed, and a failed one is not requested again until the cache
//! is cleared (the layer turned off, or another template).

use std::cell::Cell;
use std::collections::{HashMap, HashSet};
use std::rc::Rc;

use wasm_bindgen::closure::Closure;
use wasm_bindgen::JsCast;
use web_sys::HtmlImageElement;

use sward_worker::browser::describe;

/// The most images kept; beyond it, those the current frame does not draw are dropped.
const CACHE_LIMIT: usize = 256;

/// One requested tile.
struct Entry {
    image: HtmlImageElement,
    /// The template the URL was made from, so that a new template's count starts at 0.
    template: String,
    failed: Rc<Cell<bool>>,
    _on_load: Closure<dyn FnMut()>,
    _on_error: Closure<dyn FnMut()>,
}

impl Drop for Entry {
    fn drop(&mut self) {
        // The handlers are dropped with the entry: an image still loading must not call
        // them, and need not finish.
        self.image.set_onload(None);
        self.image.set_onerror(None);
        let _ = self.image.remove_attribute("src");
    }
}

/// The tile images by URL.
#[derive(Default)]
pub struct TileImages {
    entries: HashMap<String, Entry>,
}

impl TileImages {
    /// The image of `url` (made from `template`) once it has loaded, else `None`; the
    /// first call requests it, and `settled` is called when it loads or fails.
    pub fn loaded(
        &mut self,
        url: &str,
        template: &str,
        settled: impl Fn() + Clone + 'static,
    ) -> Result<Option<HtmlImageElement>, String> {
        if !self.entries.contains_key(url) {
            let entry = Self::request(url, template, settled)?;
            self.entries.insert(url.to_string(), entry);
        }
        Ok(self
            .entries
            .get(url)
            .filter(|entry| {
                !entry.failed.get() && entry.image.complete() && entry.image.natural_width() > 0
            })
            .map(|entry| entry.image.clone()))
    }

    fn request(
        url: &str,
        template: &str,
        settled: impl Fn() + Clone + 'static,
    ) -> Result<Entry, String> {
        let image = HtmlImageElement::new()
            .map_err(|e| format!("cannot make a tile image: {}", describe(&e)))?;
        image.set_cross_origin(Some("anonymous"));
        let failed = Rc::new(Cell::new(false));
        let on_load = Closure::<dyn FnMut()>::new({
            let settled = settled.clone();
            move || settled()
        });
        let on_error = Closure::<dyn FnMut()>::new({
            let failed = Rc::clone(&failed);
            move || {
                failed.set(true);
                settled();
            }
        });
        image.set_onload(Some(on_load.as_ref().unchecked_ref()));
        image.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        image.set_src(url);
        Ok(Entry {
            image,
            template: template.to_string(),
            failed,
            _on_load: on_load,
            _on_error: on_error,
        })
    }

    /// How many tiles of `template` failed to load.
    pub fn failed(&self, template: &str) -> usize {
        self.entries
            .values()
            .filter(|entry| entry.template == template && entry.failed.get())
            .count()
    }

    /// Drops the images of every other template.
    pub fn keep_template(&mut self, template: &str) {
        self.entries.retain(|_, entry| entry.template == template);
    }

    /// Past the cache's limit, drops the images not in `drawn` (the current frame's URLs).
    pub fn trim(&mut self, drawn: &HashSet<String>) {
        if self.entries.len() > CACHE_LIMIT {
            self.entries.retain(|url, _| drawn.contains(url));
        }
    }

    /// Drops every image (a failed one is requested again when next drawn).
    pub fn clear(&mut self) {
        self.entries.clear();
    }
}

#[cfg(all(test, target_arch = "wasm32"))]
mod browser_tests {
    use super::*;
    use wasm_bindgen::JsValue;
    use wasm_bindgen_futures::JsFuture;
    use wasm_bindgen_test::*;

    wasm_bindgen_test_configure!(run_in_browser);

    /// A 1×1 transparent PNG.
    const PIXEL: &str = "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhfDwAChwGA60e6kgAAAABJRU5ErkJggg==";
    const BROKEN: &str = "data:image/png;base64,AAAA";

    /// Requests `url` and waits until it loads or fails.
    async fn settle(images: &mut TileImages, url: &str) -> Option<HtmlImageElement> {
        let mut resolve_later = None;
        let promise = js_sys::Promise::new(&mut |resolve, _| resolve_later = Some(resolve));
        let resolve = resolve_later.expect("the promise gives its resolver at once");
        let first = images
            .loaded(url, "t", move || {
                let _ = resolve.call0(&JsValue::NULL);
            })
            .expect("requests");
        assert!(first.is_none(), "not loaded before the event loop turns");
        JsFuture::from(promise).await.expect("settles");
        images.loaded(url, "t", || {}).expect("cached")
    }

    /// A tile loads anonymously and is kept; a broken one is counted, once.
    #[wasm_bindgen_test]
    async fn images_load_once_and_failures_are_counted() {
        let mut images = TileImages::default();
        let image = settle(&mut images, PIXEL).await.expect("the pixel loads");
        assert_eq!(image.cross_origin().as_deref(), Some("anonymous"));
        assert_eq!(image.natural_width(), 1);
        assert!(settle(&mut images, BROKEN).await.is_none());
        assert_eq!(images.failed("t"), 1);
        assert_eq!(images.failed("other"), 0);
        assert!(images.loaded(BROKEN, "t", || {}).expect("cached").is_none());
        assert_eq!(images.failed("t"), 1);
        images.keep_template("other");
        assert_eq!(images.failed("t"), 0);
    }
}

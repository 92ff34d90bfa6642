//! What the macro emits when the declaration is wrong: the errors, plus a stub of the type and
//! its parameter struct so that code using the vehicle does not add errors of its own.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::ast::Input;

/// The errors and a stub type named as declared.
pub fn expand(input: Option<&Input>, errors: syn::Error) -> TokenStream {
    let errors = errors.into_compile_error();
    let Some(input) = input else { return errors };
    let vis = &input.vis;
    let ident = &input.ident;
    let params = format_ident!("{}Params", ident);
    let kc = quote!(::kane_core);
    quote! {
        #errors
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
        #vis struct #ident;
        #[derive(Clone, Debug, Default, PartialEq)]
        #vis struct #params;
        impl #kc::numeric::VehicleModel for #ident {
            type Params = #params;
            const NAME: &'static str = "";
            const DOF: usize = 0;
            const CONTACTS: usize = 0;
            const STATIC_LOADS: #kc::model::StaticLoads = #kc::model::StaticLoads::Equilibrium;
            fn dof_names() -> &'static [&'static str] {
                ::core::unreachable!()
            }
            fn parameter_values(_: &#params) -> ::std::vec::Vec<f64> {
                ::core::unreachable!()
            }
            fn linear_with(
                _: &#params,
                _: #kc::model::StaticLoads,
            ) -> ::core::result::Result<#kc::numeric::LinearVehicle, #kc::model::ModelError> {
                ::core::unreachable!()
            }
            fn model() -> #kc::model::Vehicle {
                ::core::unreachable!()
            }
        }
    }
}

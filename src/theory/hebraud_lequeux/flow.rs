//! Flow curves ⟨σ⟩(γ̇) of the closed form and their Herschel–Bulkley exponents.
